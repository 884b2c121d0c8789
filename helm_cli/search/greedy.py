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

from helm_cli.search.problem import ExplanationProblem, Pair, SearchResult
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
            return problem.unfinished("greedy", [], 0.0, rounds, "stopped before greedy finished")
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


def incumbent(problem: ExplanationProblem) -> int | None:
    """Greedy's explanation, the starting incumbent of ``blind`` and ``astar``: a search stopped
    by its timeout returns it rather than every relevant predicate. None when greedy itself was
    stopped (or a check was undecided)."""
    if problem.should_stop():
        return None
    result = search(problem)
    if problem.should_stop() or problem.undecided or not result.explanations:
        return None
    return result.explanations[0].mask
