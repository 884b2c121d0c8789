"""``ihs``: implicit hitting sets (SEMANTICS.md §6), the exact default.

Keep cores, sets of predicates every explanation must hit, starting from the relevance sets. A
minimum-cost hitting set ``H`` of the cores (:mod:`helm_cli.search.hitting`: weighted MaxSAT,
RC2 from `python-sat`, or a branch and bound when there are few candidates) that explains the
foils is optimal. Otherwise a pair (foil, Λ) survives ``H``: grow ``S ⊇ H`` to a
maximal set that leaves the foil possible; by monotonicity every explanation contains a predicate
of ``rel \\ S``, the new core, disjoint from ``H``, so the loop progresses. Blocking each found
explanation's supersets and continuing enumerates minimal explanations in cost order (``-k``).

Weights are ``C_p`` as exact integers (decimal fractions over a common denominator), times
``n + 1``, plus 1: the optimum is the cheapest set, and among equally cheap ones the smallest, so
zero-cost predicates never pad an explanation.
"""

from __future__ import annotations

import math
from fractions import Fraction

from helm_cli.search.hitting import hitting_sets
from helm_cli.search.problem import ExplanationProblem, Pair, SearchResult


def _weights(problem: ExplanationProblem) -> dict[int, int]:
    """Exact integer weights: costs as decimal fractions over a common denominator (whole
    costs, the usual case, skip the fractions)."""
    n = len(problem.candidate_bits)
    costs = {b: problem.costs[b] for b in problem.candidate_bits}
    if all(float(c).is_integer() for c in costs.values()):
        return {b: int(c) * (n + 1) + 1 for b, c in costs.items()}
    exact = {b: Fraction(repr(c)) for b, c in costs.items()}
    denominator = math.lcm(*(f.denominator for f in exact.values()))
    return {b: int(f * denominator) * (n + 1) + 1 for b, f in exact.items()}


def _grow(problem: ExplanationProblem, pair: Pair, hitting: int) -> int:
    """The core ``rel \\ S`` for a maximal ``S ⊇ H`` that leaves the pair's foil possible."""
    grown = hitting | ~pair.relevant & problem.candidates
    for b in sorted(
        (b for b in problem.candidate_bits if pair.relevant >> b & 1 and not hitting >> b & 1),
        key=lambda b: (-problem.costs[b], b),
    ):
        if problem.should_stop():
            break
        if problem.still_valid(pair, grown | 1 << b):
            grown |= 1 << b
    return pair.relevant & ~grown


def search(problem: ExplanationProblem, k: int = 1, heuristic: str = "") -> SearchResult:
    weights = _weights(problem)
    solver = hitting_sets(weights, sorted({p.relevant for p in problem.pairs}))
    found: list[int] = []
    rounds = 0
    lower = 0.0  # cost of the last optimal hitting set: a lower bound on the next explanation
    try:
        while len(found) < k:
            if problem.should_stop() or problem.undecided:
                return problem.unfinished(
                    "ihs", found, lower, rounds, "stopped before optimality was proven"
                )
            hitting = solver.cheapest()
            if hitting is None:  # fewer than k minimal explanations exist, and all were found
                return problem.result(
                    "ihs", found, True, lower, rounds, "every minimal explanation was found"
                )
            rounds += 1
            lower = max(lower, problem.cost(hitting))
            survivor = problem.first_unrefuted(hitting)
            if survivor is None:
                found.append(hitting)
                problem.record(hitting)
                solver.block(hitting)
                continue
            core = _grow(problem, survivor, hitting)
            if core:
                solver.add_core(core)
            # an empty core only happens when a stop or an undecided check cut the growth short
    finally:
        solver.close()
    return problem.result("ihs", found, True, problem.cost(found[0]), rounds)
