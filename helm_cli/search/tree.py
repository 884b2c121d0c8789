"""Best-first search over explanation sets, shared by ``blind`` (h = 0) and ``astar``.

Each subset of the candidate predicates is generated exactly once (a child only adds predicates
with a higher index than its parent's last), so the search is a tree and needs no closed list.
With an admissible heuristic, tree A* pops explanations in cost order, which is what ``-k``
needs; explanations are not expanded (their supersets are not minimal), and ties pop smaller
sets first so that a subset is always found before its supersets.
"""

from __future__ import annotations

import heapq
from collections.abc import Callable, Sequence

from helm_cli.search.problem import ExplanationProblem, Pair, SearchResult, is_superset_of_any

# (problem, revealed mask, index of the last predicate added, pairs unrefuted at the node) → h
Heuristic = Callable[[ExplanationProblem, int, int, Sequence[Pair]], float]
INFINITE = float("inf")


def best_first(
    problem: ExplanationProblem, k: int, heuristic: Heuristic, method: str
) -> SearchResult:
    bits = problem.candidate_bits
    found: list[int] = []
    counter = 0
    root_pairs = problem.unrefuted(0)
    h0 = heuristic(problem, 0, -1, root_pairs)
    # entries: (f, g, size, tiebreak, mask, position of last bit in `bits`, unrefuted pairs)
    frontier: list[tuple[float, float, int, int, int, int, list[Pair]]] = [
        (h0, 0.0, 0, 0, 0, -1, root_pairs)
    ]
    expanded = 0
    lower = h0
    while frontier:
        if problem.should_stop():
            message = "stopped before the search finished"
            if not found:
                found.append(problem.incumbent())
                message += "; returning the set of every relevant predicate"
            return problem.result(method, found, False, lower, expanded, message)
        f, g, size, _, mask, last, pairs = heapq.heappop(frontier)
        lower = max(lower, f) if not found else lower
        if not pairs:
            if not is_superset_of_any(mask, found):
                found.append(mask)
                if len(found) >= k:
                    return problem.result(
                        method, found, True, (found[0] and problem.cost(found[0])) or 0.0, expanded
                    )
            continue
        if is_superset_of_any(mask, found):
            continue
        expanded += 1
        for position in range(last + 1, len(bits)):
            bit = bits[position]
            child = mask | (1 << bit)
            child_pairs = [
                p for p in pairs if not (p.relevant >> bit & 1) or problem.still_valid(p, child)
            ]
            h = heuristic(problem, child, position, child_pairs) if child_pairs else 0.0
            if h == INFINITE:
                continue
            cost = g + problem.costs[bit]
            counter += 1
            heapq.heappush(
                frontier, (cost + h, cost, size + 1, counter, child, position, child_pairs)
            )
    exhausted = "every minimal explanation was found" if found else "no explanation exists"
    return problem.result(
        method,
        found,
        True,
        problem.cost(found[0]) if found else INFINITE,
        expanded,
        exhausted if len(found) < k else "",
    )
