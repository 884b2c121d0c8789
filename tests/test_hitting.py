"""Minimum-weight hitting sets (search/hitting.py): the branch and bound and RC2 must find the
same minimum weight as a brute force over every subset, through a run of added cores and
blocked sets like the ones ``ihs`` makes, and each answer must be feasible."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from helm_cli.search.hitting import SMALL, BranchAndBound, MaxSat, hitting_sets


def feasible(mask: int, cores: list[int], blocked: list[int]) -> bool:
    return all(mask & c for c in cores) and all(b & ~mask for b in blocked)


def brute_force(weights: dict[int, int], cores: list[int], blocked: list[int]) -> int | None:
    """The minimum weight over every subset of the candidates (``None``: infeasible)."""
    candidates = sorted(weights)
    best: int | None = None
    for subset in range(1 << len(candidates)):
        mask = sum(1 << b for i, b in enumerate(candidates) if subset >> i & 1)
        if feasible(mask, cores, blocked):
            w = sum(weights[b] for b in candidates if mask >> b & 1)
            best = w if best is None else min(best, w)
    return best


@st.composite
def instances(draw: st.DrawFn) -> tuple[dict[int, int], list[int], list[tuple[str, int]]]:
    bits = draw(st.lists(st.integers(0, 20), min_size=1, max_size=7, unique=True))
    weights = {b: draw(st.integers(1, 60)) for b in bits}
    everything = sum(1 << b for b in bits)
    # mostly over the candidates; sometimes with other predicates, which no set can use
    masks = st.integers(0, everything).map(lambda m: m & everything) | st.integers(0, 2**21 - 1)
    cores = draw(st.lists(masks, max_size=4))
    # later steps: add a core, or block the answer just found (what ihs does)
    steps = draw(st.lists(st.tuples(st.sampled_from(["core", "block"]), masks), max_size=6))
    return weights, cores, steps


@settings(max_examples=300, deadline=None)
@given(instances())
def test_branch_and_bound_and_rc2_agree_with_brute_force(
    case: tuple[dict[int, int], list[int], list[tuple[str, int]]],
) -> None:
    weights, cores, steps = case
    solvers = [BranchAndBound(weights, cores), MaxSat(weights, cores)]
    cores, blocked = list(cores), []
    try:
        for kind, mask in [("start", 0), *steps]:
            if kind == "core":
                cores.append(mask)
                for s in solvers:
                    s.add_core(mask)
            answers = [s.cheapest() for s in solvers]
            expected = brute_force(weights, cores, blocked)
            for answer in answers:
                if expected is None:
                    assert answer is None
                    continue
                assert answer is not None and feasible(answer, cores, blocked)
                assert sum(weights[b] for b in weights if answer >> b & 1) == expected
            if kind == "block" and answers[0] is not None:
                blocked.append(answers[0])
                for s in solvers:
                    s.block(answers[0])
    finally:
        for s in solvers:
            s.close()


def test_the_size_picks_the_solver() -> None:
    small = {b: 1 for b in range(SMALL)}
    large = {b: 1 for b in range(SMALL + 1)}
    assert isinstance(hitting_sets(small, [1]), BranchAndBound)
    solver = hitting_sets(large, [1])
    assert isinstance(solver, MaxSat)
    assert solver.cheapest() == 1
    solver.close()
