"""Method name → search function: the CLI looks methods up here, never in an if-chain."""

from __future__ import annotations

from collections.abc import Callable, Mapping

from helm_cli.search import astar, blind, greedy, ihs
from helm_cli.search.problem import ExplanationProblem, SearchResult

SearchFunction = Callable[[ExplanationProblem, int, str], SearchResult]

METHODS: Mapping[str, SearchFunction] = {
    "ihs": ihs.search,
    "astar": astar.search,
    "blind": blind.search,
    "greedy": greedy.search,
}
DEFAULT_METHOD = "ihs"
