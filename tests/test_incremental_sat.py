"""The incremental SAT formula (semantics/incremental.py): one formula per plan, every model of
its scope decided under assumptions, must agree with the checker's stages and with brute force
in every node, whatever order the models are asked in (clauses learnt for one model are reused
for the next), and when the checker has to widen a formula's scope part-way."""

from __future__ import annotations

import pickle
from collections import Counter

import pytest
from hypothesis import event, given, settings
from hypothesis import strategies as st
from strategies import RandomTask, all_nodes, random_steps, random_tasks
from test_abstract_semantics import (
    GuardedCase,
    atom,
    compiled_case,
    guarded_cases,
    guarded_task,
    lit,
    reference_valid,
)

from helm_cli.abstraction.consistency import FoilReport, FoilStatus
from helm_cli.compiling.compiled import CompiledTask, GroundAction
from helm_cli.semantics import incremental
from helm_cli.semantics.abstract import (
    PLAN_FORMULAS,
    QUICK_CONFLICTS,
    AbstractChecker,
    ModelCheck,
    Verdict,
)
from helm_cli.semantics.incremental import PlanFormula
from helm_cli.semantics.validation import Semantics

long_plans = st.lists(st.integers(0, 1000), min_size=1, max_size=14)


def shuffled_nodes(compiled: CompiledTask, rng: object) -> list[frozenset[str]]:
    nodes = list(all_nodes(compiled.predicates))
    rng.shuffle(nodes)  # type: ignore[attr-defined]
    return nodes


def agrees_with_brute_force(
    checker: AbstractChecker,
    case: GuardedCase,
    actions: tuple[GroundAction, ...],
    nodes: list[frozenset[str]],
) -> None:
    """The checker's verdict in each node, in the order given, is the brute force's."""
    task, steps = case
    for hidden in nodes:
        got = checker.check(actions, checker.compiled.predicate_mask(hidden))
        assert got.valid == reference_valid(task, steps, hidden, strict=False), sorted(hidden)


@settings(max_examples=300, deadline=None)
@given(random_tasks(max_predicates=4, max_actions=5), long_plans)
def test_one_formula_equals_the_checker_and_brute_force_in_every_node(
    rt: RandomTask, indices: list[int]
) -> None:
    compiled = rt.compiled()
    actions = rt.plan(compiled, indices)
    steps = random_steps(rt, indices)
    everything = compiled.predicate_mask(compiled.predicates)
    formula = PlanFormula(compiled, actions, everything, compiled.reads(actions))
    one_shot = AbstractChecker(compiled, Semantics.NOOP)
    try:
        for hidden in all_nodes(compiled.predicates):
            lam = compiled.predicate_mask(hidden)
            expected = reference_valid(rt.task, steps, hidden, strict=False)
            assert formula.valid(lam, 0) == expected, sorted(hidden)
            # the checker's own answer, through its stages, on a list (its own formula)
            assert one_shot.check(list(actions), lam).valid == expected, sorted(hidden)
            event("valid" if expected else "invalid")
    finally:
        formula.close()


@settings(max_examples=300, deadline=None)
@given(guarded_cases(), st.data())
def test_a_narrower_scope_answers_for_each_of_its_models(
    case: GuardedCase, data: st.DataObject
) -> None:
    """A step whose precondition predicates all lie outside the scope is certain in every
    model the formula answers for: folded to a constant or a literal, or given a variable that
    must be true when its literals hold."""
    task, steps = case
    compiled, actions = compiled_case(case)
    names = sorted(data.draw(st.sets(st.sampled_from(sorted(compiled.predicates)))))
    formula = PlanFormula(
        compiled, actions, compiled.predicate_mask(names), compiled.reads(actions)
    )
    try:
        for hidden in all_nodes(names):
            expected = reference_valid(task, steps, hidden, strict=False)
            assert formula.valid(compiled.predicate_mask(hidden), 0) == expected, sorted(hidden)
    finally:
        formula.close()


def test_a_certain_step_fires_whenever_its_literals_hold() -> None:
    """With only ``h`` hideable, ``a2`` (no ``h`` in its precondition) is certain in every model
    of the scope; its literals are variables, set by the uncertain ``a0`` and ``a1``. The goal
    needs both to fire, and then ``a2`` must fire and delete ``q2``: invalid. (The random
    cases above almost never build this shape.)"""
    task = guarded_task(
        {
            "a0": ([lit("h")], [atom("q0")], []),
            "a1": ([lit("h")], [atom("q1")], []),
            "a2": ([lit("q0"), lit("q1")], [], [atom("q2")]),
        },
        {"h", "q2"},
        [("q0", True), ("q1", True), ("q2", True)],
    )
    steps: list[tuple[str, tuple[str, ...]]] = [("a0", ()), ("a1", ()), ("a2", ())]
    compiled, actions = compiled_case((task, steps))
    h = compiled.predicate_mask(["h"])
    formula = PlanFormula(compiled, actions, h, compiled.reads(actions))
    try:
        assert not reference_valid(task, steps, frozenset({"h"}), strict=False)
        assert formula.valid(h, 0) is False
        assert formula.valid(0, 0) is False
    finally:
        formula.close()


@settings(max_examples=300, deadline=None)
@given(random_tasks(max_predicates=4, max_actions=5), long_plans, st.randoms())
def test_checker_formulas_in_any_order_of_models(
    rt: RandomTask, indices: list[int], rng: object
) -> None:
    """Belief limit 0: every check the cheap stages leave goes to the plan's one formula, asked
    in a random order of models, so its scope sometimes has to grow and be rebuilt."""
    compiled = rt.compiled()
    actions = rt.plan(compiled, indices)
    steps = random_steps(rt, indices)
    nodes = list(all_nodes(compiled.predicates))
    rng.shuffle(nodes)  # type: ignore[attr-defined]
    checker = AbstractChecker(compiled, Semantics.NOOP, conflict_budget=0, belief_limit=0)
    for hidden in nodes:
        got = checker.check(actions, compiled.predicate_mask(hidden))
        assert got.verdict is not Verdict.UNDECIDED
        event(f"decided by {got.method}")
        assert got.valid == reference_valid(rt.task, steps, hidden, strict=False), sorted(hidden)


def test_guarded_plans_one_formula_in_any_order_of_models() -> None:
    """Plans whose steps are uncertain once ``h`` (or a ``q``) is hidden, with adds and deletes
    on shared atoms: here the cheap stages often cannot decide, and the formula must."""
    methods: Counter[str] = Counter()

    @settings(max_examples=300, deadline=None, database=None)
    @given(guarded_cases(), st.randoms())
    def run(case: GuardedCase, rng: object) -> None:
        task, steps = case
        compiled, actions = compiled_case(case)
        nodes = shuffled_nodes(compiled, rng)
        checker = AbstractChecker(compiled, Semantics.NOOP, conflict_budget=0, belief_limit=0)
        everything = compiled.predicate_mask(compiled.predicates)
        formula = PlanFormula(compiled, actions, everything, compiled.reads(actions))
        try:
            for hidden in nodes:
                lam = compiled.predicate_mask(hidden)
                expected = reference_valid(task, steps, hidden, strict=False)
                got = checker.check(actions, lam)
                methods[got.method] += 1
                assert got.valid == expected, sorted(hidden)
                if not expected:  # worded on demand, by the three-valued pass where it can
                    assert got.reason, (sorted(hidden), got.method)
                assert formula.valid(lam, 0) == expected, sorted(hidden)
        finally:
            formula.close()

    run()
    # every node also went through a formula directly; the checker itself reached one too
    assert methods["sat"] >= 5, methods


def test_a_probe_that_runs_out_falls_back_exactly(monkeypatch: pytest.MonkeyPatch) -> None:
    """Once a plan has a formula, a check first gets ``QUICK_CONFLICTS`` conflicts; when they
    run out (here: always), the witnesses and then a solve with the full budget decide it, and
    the answer is still exact."""
    calls: Counter[str] = Counter()
    original = PlanFormula.valid

    def probe_runs_out(self: PlanFormula, hidden: int, conflict_budget: int) -> bool | None:
        if conflict_budget == QUICK_CONFLICTS:
            calls["probe"] += 1
            return None
        calls["full"] += 1
        return original(self, hidden, conflict_budget)

    monkeypatch.setattr(PlanFormula, "valid", probe_runs_out)

    @settings(max_examples=200, deadline=None, database=None)
    @given(guarded_cases(), st.randoms())
    def run(case: GuardedCase, rng: object) -> None:
        compiled, actions = compiled_case(case)
        checker = AbstractChecker(compiled, Semantics.NOOP, belief_limit=0)
        agrees_with_brute_force(checker, case, actions, shuffled_nodes(compiled, rng))

    run()
    assert calls["probe"] >= 5 and calls["full"] >= 5, calls


def test_the_robots_verdict_is_made_once_per_plan(monkeypatch: pytest.MonkeyPatch) -> None:
    """𝕄_min and then the search ask for the robot's model: one progression answers both."""
    from helm_cli.semantics import abstract

    runs: Counter[int] = Counter()
    original = abstract.is_valid

    def counted(compiled: CompiledTask, actions: tuple[GroundAction, ...], how: Semantics) -> bool:
        runs[id(actions)] += 1
        return original(compiled, actions, how)

    monkeypatch.setattr(abstract, "is_valid", counted)

    @settings(max_examples=100, deadline=None, database=None)
    @given(guarded_cases(), st.randoms())
    def run(case: GuardedCase, rng: object) -> None:
        compiled, actions = compiled_case(case)
        checker = AbstractChecker(compiled, Semantics.NOOP)
        runs.clear()
        nodes = [frozenset(), *shuffled_nodes(compiled, rng), frozenset()]
        agrees_with_brute_force(checker, case, actions, nodes)
        assert list(runs.values()) == [1]

    run()


@pytest.mark.parametrize("direct", [True, False])
def test_clauses_reach_the_solver_either_way(direct: bool, monkeypatch: pytest.MonkeyPatch) -> None:
    """The formula is loaded through python-sat's C function when it is there, else through
    the public ``add_clause``: both give the same answers."""
    if not direct:  # as if a python-sat release had renamed it
        monkeypatch.setattr(incremental, "C_ADD_CLAUSE", "no_such_function")

    @settings(max_examples=150, deadline=None, database=None)
    @given(guarded_cases())
    def run(case: GuardedCase) -> None:
        task, steps = case
        compiled, actions = compiled_case(case)
        everything = compiled.predicate_mask(compiled.predicates)
        formula = PlanFormula(compiled, actions, everything, compiled.reads(actions))
        assert (formula._handle is not None) == direct
        try:
            for hidden in all_nodes(compiled.predicates):
                expected = reference_valid(task, steps, hidden, strict=False)
                assert formula.valid(compiled.predicate_mask(hidden), 0) == expected
        finally:
            formula.close()

    run()


@settings(max_examples=40, deadline=None)
@given(random_tasks(max_predicates=3, max_actions=4), st.lists(long_plans, min_size=2, max_size=4))
def test_more_plans_than_the_checker_keeps(rt: RandomTask, many: list[list[int]]) -> None:
    """Past ``PLAN_FORMULAS`` plans the oldest formulas are dropped; asking again rebuilds
    them, and a plan never gets another plan's formula (they are kept by identity)."""
    compiled = rt.compiled()
    checker = AbstractChecker(compiled, Semantics.NOOP, conflict_budget=0, belief_limit=0)
    top = compiled.predicate_mask(compiled.predicates)
    cases = [(rt.plan(compiled, indices), random_steps(rt, indices)) for indices in many]
    expected = [
        reference_valid(rt.task, steps, frozenset(compiled.predicates), strict=False)
        for _, steps in cases
    ]
    for _ in range(PLAN_FORMULAS // len(cases) + 2):
        # fresh tuples each round: equal plans, new identities
        for (actions, _), answer in zip(cases, expected, strict=True):
            assert checker.check(tuple(actions), top).valid == answer


def test_lazy_words_survive_pickling() -> None:
    """Checks and foil reports word failures on demand; sent to a worker process or the task
    cache they carry their words, not the function that makes them."""
    calls: list[int] = []

    def words() -> str:
        calls.append(1)
        return "goal (g) cannot be reached"

    check = ModelCheck(Verdict.INVALID, "three-valued", words)
    assert not calls  # nothing worded yet
    again = pickle.loads(pickle.dumps(check))
    assert (again.verdict, again.method, again.reason) == (check.verdict, "three-valued", words())
    report = FoilReport("f.plan", FoilStatus.CONSIDERED, lambda: check.reason)
    assert pickle.loads(pickle.dumps(report)).reason == "goal (g) cannot be reached"
    assert len(calls) == 2  # once for the pickle, once for the comparison; then cached
    assert check.reason == words() and len(calls) == 3
