"""``greedy``: the paper's Algorithm 1, corrected for non-additive resolution (SEMANTICS.md §5).

Each round reveals the predicate minimising ``C_p / |pairs newly refuted|``, where "refuted" is
checked in the models actually reached after revealing the current set plus ``p`` — never by
adding up precomputed single-predicate resolution sets, which Proposition 5 wrongly allows. When
no single predicate refutes anything (the contract's ``⟨a, b⟩`` example), the round falls back to
the cheapest pair of predicates that does, and failing that to the whole relevance set of the
first unrefuted pair, which always refutes it. A final pass drops predicates that turned out
unnecessary, and the result is verified: greedy never returns a set that does not explain.
"""

from __future__ import annotations

from itertools import combinations

from helm_cli.search.problem import ExplanationProblem, Pair, SearchResult, SearchStatus
from helm_cli.search.tree import INFINITE


def _gain(problem: ExplanationProblem, revealed: int, pairs: list[Pair]) -> int:
    return sum(1 for p in pairs if not problem.still_valid(p, revealed))


def _best_single(problem: ExplanationProblem, chosen: int, pairs: list[Pair]) -> int | None:
    best, best_key = None, (INFINITE, 0.0, 0)
    for b in problem.candidate_bits:
        if chosen >> b & 1:
            continue
        gain = _gain(problem, chosen | 1 << b, [p for p in pairs if p.relevant >> b & 1])
        if gain:
            key = (problem.costs[b] / gain, problem.costs[b], b)
            if key < best_key:
                best, best_key = 1 << b, key
    return best


def _best_pair(problem: ExplanationProblem, chosen: int, pairs: list[Pair]) -> int | None:
    focus = pairs[0]
    bits = [b for b in problem.candidate_bits if focus.relevant >> b & 1 and not chosen >> b & 1]
    best, best_key = None, (INFINITE, 0.0)
    for a, b in combinations(bits, 2):
        step = 1 << a | 1 << b
        gain = _gain(problem, chosen | step, pairs)
        if gain:
            cost = problem.costs[a] + problem.costs[b]
            key = (cost / gain, cost)
            if key < best_key:
                best, best_key = step, key
        if problem.should_stop():
            break
    return best


def search(problem: ExplanationProblem, k: int = 1, heuristic: str = "") -> SearchResult:
    chosen = 0
    pairs = problem.unrefuted(0)
    rounds = 0
    while pairs:
        if problem.should_stop():
            # what greedy chose plus every predicate relevant to a pair still unrefuted: each such
            # pair is refuted by its whole relevance set, and revealing more never undoes that
            partial = chosen
            for pair in pairs:
                partial |= pair.relevant
            problem.record(partial)
            return problem.unfinished(
                "greedy",
                [partial],
                0.0,
                rounds,
                "stopped before greedy finished; returning its choices so far plus every "
                "predicate relevant to the foils it had not refuted yet",
            )
        rounds += 1
        step = _best_single(problem, chosen, pairs) or _best_pair(problem, chosen, pairs)
        if step is None:  # no single or pair refutes anything: the first pair's relevance set
            step = pairs[0].relevant & ~chosen
        chosen |= step
        pairs = problem.unrefuted(chosen, pairs)
    for b in sorted(
        (b for b in problem.candidate_bits if chosen >> b & 1), key=lambda b: -problem.costs[b]
    ):
        if problem.explains(chosen & ~(1 << b)):
            chosen &= ~(1 << b)
    assert problem.explains(chosen), "greedy must verify its result"
    problem.record(chosen)
    note = "greedy: not proven optimal" + ("; -k is ignored by greedy" if k > 1 else "")
    return problem.result("greedy", [chosen], False, 0.0, rounds, note)


def incumbent(problem: ExplanationProblem) -> tuple[int, str] | None:
    """Greedy's explanation and how to call it: the starting incumbent of ``blind`` and
    ``astar``, so that a search stopped by its timeout returns it rather than every relevant
    predicate. Greedy runs under the same timeout; stopped, its partial choice (completed by the
    relevant predicates of what it had not refuted) is still an explanation. None when a check
    was undecided."""
    result = search(problem)
    if problem.undecided or not result.explanations:
        return None
    finished = result.status is SearchStatus.FEASIBLE and not problem.should_stop()
    name = "greedy's explanation" if finished else "greedy's unfinished explanation"
    return result.explanations[0].mask, name
