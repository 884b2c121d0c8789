"""``blind``: uniform-cost search over explanation sets (optimal; the paper's baseline), started
from greedy's explanation as its incumbent so that a stopped search still returns something good."""

from __future__ import annotations

from collections.abc import Sequence

from helm_cli.search import greedy
from helm_cli.search.problem import ExplanationProblem, Pair, SearchResult
from helm_cli.search.tree import best_first


def _zero(problem: ExplanationProblem, mask: int, last: int, pairs: Sequence[Pair]) -> float:
    return 0.0


def search(problem: ExplanationProblem, k: int = 1, heuristic: str = "") -> SearchResult:
    return best_first(problem, k, _zero, "blind", incumbent=greedy.incumbent(problem))
