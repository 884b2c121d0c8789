"""``astar``: A* over explanation sets.

``hitting-set`` (default, admissible): every unrefuted pair needs one more predicate from its
relevance set among those the node may still add (higher index); pairwise disjoint such sets
need distinct predicates, so the sum of their cheapest members is a lower bound. ``paper``: the
HELM paper's inadmissible heuristic, the greedy set-cover cost over over-approximated resolution
sets (a predicate "resolves" every pair whose relevance set contains it), for reproducing its
table; with it the first explanation is not guaranteed optimal.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import replace

from helm_cli.search import greedy
from helm_cli.search.problem import ExplanationProblem, Pair, SearchResult, SearchStatus
from helm_cli.search.tree import INFINITE, best_first


def _available(problem: ExplanationProblem, pair: Pair, last: int) -> list[int]:
    return [b for b in problem.candidate_bits[last + 1 :] if pair.relevant >> b & 1]


def hitting_set_bound(
    problem: ExplanationProblem, mask: int, last: int, pairs: Sequence[Pair]
) -> float:
    sets = []
    for pair in pairs:
        available = _available(problem, pair, last)
        if not available:
            return INFINITE
        sets.append(available)
    sets.sort(key=len)
    used = 0
    bound = 0.0
    for available in sets:
        bits = 0
        for b in available:
            bits |= 1 << b
        if bits & used:
            continue
        used |= bits
        bound += min(problem.costs[b] for b in available)
    return bound


def paper_heuristic(
    problem: ExplanationProblem, mask: int, last: int, pairs: Sequence[Pair]
) -> float:
    uncovered = set(range(len(pairs)))
    resolves = {
        b: {i for i, p in enumerate(pairs) if p.relevant >> b & 1}
        for b in problem.candidate_bits[last + 1 :]
    }
    total = 0.0
    while uncovered:
        best, best_ratio = None, INFINITE
        for b, covered in resolves.items():
            gain = len(covered & uncovered)
            if gain:
                ratio = problem.costs[b] / gain
                if ratio < best_ratio:
                    best, best_ratio = b, ratio
        if best is None:
            return INFINITE
        total += problem.costs[best]
        uncovered -= resolves.pop(best)
    return total


HEURISTICS: Mapping[str, Callable[[ExplanationProblem, int, int, Sequence[Pair]], float]] = {
    "hitting-set": hitting_set_bound,
    "paper": paper_heuristic,
}


def search(problem: ExplanationProblem, k: int = 1, heuristic: str = "hitting-set") -> SearchResult:
    result = best_first(
        problem,
        k,
        HEURISTICS[heuristic or "hitting-set"],
        "astar",
        incumbent=greedy.incumbent(problem),
        admissible=heuristic != "paper",
    )
    if heuristic == "paper" and result.optimal:
        return replace(
            result,
            status=SearchStatus.FEASIBLE,
            message="the paper's heuristic is inadmissible: optimality not proven",
        )
    return result
