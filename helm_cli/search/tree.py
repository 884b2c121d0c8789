"""Best-first search over explanation sets, shared by ``blind`` (h = 0) and ``astar``.

Each subset of the candidate predicates is generated exactly once (a child only adds predicates
with a higher index than its parent's last), so the search is a tree and needs no closed list.
With an admissible heuristic, tree A* pops explanations in cost order, which is what ``-k``
needs; explanations are not expanded (their supersets are not minimal), and ties pop smaller
sets first so that a subset is always found before its supersets.

A node keeps its unrefuted pairs as a bitmask over ``problem.pairs`` (a list per node took GBs on
rovers with ``-k 2``), and the frontier is capped: these are exponential baselines, and a search
that would exhaust the machine's memory stops instead, unproven, like a timeout.
"""

from __future__ import annotations

import heapq
from collections.abc import Callable, Sequence
from dataclasses import replace

from helm_cli.compiling.masks import bits
from helm_cli.search.problem import ExplanationProblem, Pair, SearchResult, is_superset_of_any

# (problem, revealed mask, index of the last predicate added, pairs unrefuted at the node) → h
Heuristic = Callable[[ExplanationProblem, int, int, Sequence[Pair]], float]
INFINITE = float("inf")
MAX_FRONTIER = 2_000_000
IHS_SUGGESTION = "; --method ihs (the default) is exact too and usually far faster"


def _pairs(problem: ExplanationProblem, mask: int) -> list[Pair]:
    return [problem.pairs[i] for i in bits(mask)]


def best_first(
    problem: ExplanationProblem,
    k: int,
    heuristic: Heuristic,
    method: str,
    max_frontier: int = MAX_FRONTIER,
    incumbent: tuple[int, str] | None = None,
    admissible: bool = True,
) -> SearchResult:
    """``incumbent`` (greedy's explanation, and what to call it) is what a stopped search returns
    when it found nothing yet; with ``k == 1`` its cost also prunes nodes that cannot beat it
    (``f`` above it with an admissible heuristic, ``g`` otherwise), which keeps every optimum."""
    bits = problem.candidate_bits
    index = {pair: i for i, pair in enumerate(problem.pairs)}
    found: list[int] = []
    counter = 0
    root = problem.unrefuted(0)
    root_mask = sum(1 << index[p] for p in root)
    h0 = heuristic(problem, 0, -1, root)
    # entries: (f, g, size, tiebreak, revealed mask, position of last bit added, unrefuted mask)
    frontier: list[tuple[float, float, int, int, int, int, int]] = [
        (h0, 0.0, 0, 0, 0, -1, root_mask)
    ]
    expanded = 0
    start, source = incumbent if incumbent is not None else (None, "")
    upper = problem.cost(start) if start is not None and k == 1 else INFINITE
    lower = h0  # with an admissible heuristic: a lower bound on the optimum
    while frontier:
        if problem.should_stop() or len(frontier) > max_frontier:
            message = "stopped before the search finished"
            if len(frontier) > max_frontier:  # a resource limit, reported like a timeout
                message = f"frontier exceeded {max_frontier:,} nodes; stopped unproven"
                problem.request_stop()
            result = problem.unfinished(method, found, lower, expanded, message, start, source)
            return replace(result, message=result.message + IHS_SUGGESTION)
        f, g, size, _, mask, last, unrefuted = heapq.heappop(frontier)
        if not unrefuted:
            if not is_superset_of_any(mask, found):
                found.append(mask)
                problem.record(mask)
                lower = problem.cost(found[0])
                if len(found) >= k:
                    return problem.result(method, found, True, lower, expanded)
            continue
        if not found:
            lower = max(lower, f)
        if is_superset_of_any(mask, found):
            continue
        expanded += 1
        pairs = _pairs(problem, unrefuted)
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
            if cost + (h if admissible else 0.0) > upper:
                continue
            counter += 1
            child_mask = sum(1 << index[p] for p in child_pairs)
            heapq.heappush(
                frontier, (cost + h, cost, size + 1, counter, child, position, child_mask)
            )
    # the frontier ran dry: fewer than k minimal explanations exist, and all were found
    message = "every minimal explanation was found" if found else "no explanation exists"
    return problem.result(method, found, True, lower, expanded, message)
