"""Validity in abstract models ``M_Λ`` (SEMANTICS.md §2, §3, §5) against a brute-force reference.

The reference below reads the contract literally and shares nothing with helm-cli's compiled
masks: it grounds the lifted :class:`ActionSchema` of the task by substitution, keeps states as
frozensets of ground atoms, removes every literal over a dropped predicate, and enumerates every
resolution of the non-deterministic choices (under ``noop`` each uncertain step whose visible
precondition holds is either applied or not; under ``strict`` a step whose visible precondition
fails ends the execution, and an uncertain step whose visible precondition holds is applied).

:class:`AbstractChecker` (three-valued pass, witness, SAT) and the plain belief tracker
:func:`belief_check` must both agree with it in every node of the complete lattice over all the
predicates of random small STRIPS tasks, and on CNF formulas written as plans, which force the SAT
stage. The contract's §5 counterexample is checked through the library and through
``helm-cli lattice``.
"""

from __future__ import annotations

import functools
import itertools
import json
import random
from collections import Counter
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path

import pytest
from click.testing import CliRunner
from conftest import DATA
from hypothesis import event, given, settings
from hypothesis import strategies as st
from strategies import RandomTask, Step, all_nodes, exact, plans, random_steps, random_tasks

from helm_cli.cli.main import cli
from helm_cli.compiling.compiled import CompiledTask, GroundAction, compile_plan
from helm_cli.loading.load import load_domain, load_task
from helm_cli.loading.plans import parse_plan_text, read_plan
from helm_cli.loading.task import (
    ActionSchema,
    AtomSchema,
    Domain,
    GroundAtom,
    LiteralSchema,
    PredicateSig,
    Problem,
    Task,
)
from helm_cli.semantics.abstract import (
    DEFAULT_BELIEF_LIMIT,
    AbstractChecker,
    ModelCheck,
    Verdict,
)
from helm_cli.semantics.beliefs import belief_check
from helm_cli.semantics.validation import Semantics

ADDITIVITY = DATA / "lattice" / "additivity"


# the reference -------------------------------------------------------------------------------


@dataclass(frozen=True)
class RefAction:
    """A ground action seen from ``M_Λ``: visible literals only, and whether it is uncertain."""

    equalities_hold: bool
    pre: frozenset[tuple[GroundAtom, bool]]
    add: frozenset[GroundAtom]
    delete: frozenset[GroundAtom]
    uncertain: bool

    def holds(self, state: frozenset[GroundAtom]) -> bool:
        return self.equalities_hold and all((atom in state) == pos for atom, pos in self.pre)

    def apply(self, state: frozenset[GroundAtom]) -> frozenset[GroundAtom]:
        return (state - self.delete) | self.add  # adds win


def ref_action(task: Task, step: Step, hidden: frozenset[str]) -> RefAction:
    name, args = step
    schema = task.domain.actions[name]
    binding = dict(zip((p.name for p in schema.params), args, strict=True))

    def ground(predicate: str, terms: tuple[str, ...]) -> GroundAtom:
        return (predicate, *(binding.get(t, t) for t in terms))

    return RefAction(
        equalities_hold=all(
            (binding.get(e.left, e.left) == binding.get(e.right, e.right)) == e.positive
            for e in schema.equalities
        ),
        pre=frozenset(
            (ground(lit.atom.predicate, lit.atom.args), lit.positive)
            for lit in schema.pre
            if lit.atom.predicate not in hidden
        ),
        add=frozenset(ground(a.predicate, a.args) for a in schema.add if a.predicate not in hidden),
        delete=frozenset(
            ground(a.predicate, a.args) for a in schema.delete if a.predicate not in hidden
        ),
        uncertain=any(lit.atom.predicate in hidden for lit in schema.pre),
    )


def executions(
    steps: Sequence[RefAction], state: frozenset[GroundAtom], strict: bool
) -> Iterator[frozenset[GroundAtom]]:
    """The final state of every resolution of the choices that does not fail (one per choice)."""
    if not steps:
        yield state
        return
    first, rest = steps[0], steps[1:]
    if not first.holds(state):
        if not strict:
            yield from executions(rest, state, strict)
        return
    yield from executions(rest, first.apply(state), strict)
    if first.uncertain and not strict:
        yield from executions(rest, state, strict)


def reference_valid(task: Task, plan: Sequence[Step], hidden: frozenset[str], strict: bool) -> bool:
    steps = [ref_action(task, s, hidden) for s in plan]
    init = frozenset(a for a in task.problem.init if a[0] not in hidden)
    goal = [(a, pos) for a, pos in task.problem.goal if a[0] not in hidden]
    return any(
        all((a in final) == pos for a, pos in goal) for final in executions(steps, init, strict)
    )


# random tasks: every node, both semantics ----------------------------------------------------


@settings(max_examples=250, deadline=None)
@given(random_tasks(), plans)
def test_checker_and_beliefs_equal_brute_force_in_every_node(
    rt: RandomTask, indices: list[int]
) -> None:
    compiled = rt.compiled()
    actions = rt.plan(compiled, indices)
    steps = random_steps(rt, indices)
    predicates = compiled.predicates
    for semantics in Semantics:
        strict = semantics is Semantics.STRICT
        checker = AbstractChecker(compiled, semantics)
        for hidden in all_nodes(predicates):
            lam = compiled.predicate_mask(hidden)
            expected = reference_valid(rt.task, steps, hidden, strict)
            got = checker.check(actions, lam)
            event(f"{semantics.value}: decided by {got.method}")
            assert exact(got) == expected, (semantics, sorted(hidden), got)
            assert exact(belief_check(checker, actions, lam)) == expected, (semantics, hidden)
            if not expected:
                assert got.reason, (semantics, sorted(hidden))


@settings(max_examples=200, deadline=None)
@given(random_tasks(), plans)
def test_validity_is_monotone_in_the_dropped_predicates(rt: RandomTask, indices: list[int]) -> None:
    compiled = rt.compiled()
    actions = rt.plan(compiled, indices)
    full = compiled.predicate_mask(compiled.predicates)
    nodes = list(range(full + 1))
    for semantics in Semantics:
        checker = AbstractChecker(compiled, semantics)
        valid = {lam: exact(checker.check(actions, lam)) for lam in nodes}
        for low, high in itertools.product(nodes, nodes):
            if low & high == low and valid[low]:
                assert valid[high], (semantics, compiled.predicate_names(low), high)
        if valid[0]:  # valid in the robot's model: valid everywhere
            event(f"{semantics.value}: valid in the concrete model")
            assert all(valid.values()), semantics


# guarded plans: many uncertain steps with overlapping adds and deletes ------------------------
#
# Every action may need the 0-ary guard ``h``; with ``h`` dropped those steps are uncertain. Their
# visible preconditions and effects act on four 0-ary atoms, so the three-valued pass often says
# "unknown" and the SAT encoding has to track atoms whose value depends on earlier choices through
# adds and deletes alike.

GUARDED = ("q0", "q1", "q2", "q3")


Effects = tuple[list[LiteralSchema], list[AtomSchema], list[AtomSchema]]  # pre, add, delete


def guarded_task(actions: dict[str, Effects], init: set[str], goal: list[tuple[str, bool]]) -> Task:
    names = ("h", *GUARDED)
    domain = Domain(
        name="guarded",
        file="guarded.pddl",
        requirements=frozenset({":strips", ":negative-preconditions"}),
        parent={},
        constants={},
        predicates={p: PredicateSig(p, (), i + 1) for i, p in enumerate(names)},
        functions={},
        actions={
            name: ActionSchema(
                name=name,
                params=(),
                pre=tuple(pre),
                equalities=(),
                add=tuple(add),
                delete=tuple(dict.fromkeys(delete)),
                cost=None,
                line=i + 1,
            )
            for i, (name, (pre, add, delete)) in enumerate(actions.items())
        },
        uses_action_costs=False,
    )
    problem = Problem(
        name="guarded-1",
        file="guarded-1.pddl",
        domain_name="guarded",
        objects={},
        init=frozenset((q,) for q in init),
        goal=tuple(((q,), positive) for q, positive in goal),
        function_values={},
    )
    return Task(domain, problem)


def lit(name: str, positive: bool = True) -> LiteralSchema:
    return LiteralSchema(AtomSchema(name, ()), positive)


def atom(name: str) -> AtomSchema:
    return AtomSchema(name, ())


@st.composite
def guarded_cases(draw: st.DrawFn) -> tuple[Task, list[Step]]:
    atoms = [atom(q) for q in GUARDED]
    actions: dict[str, Effects] = {}
    for i in range(draw(st.integers(1, 5))):
        pre = [
            LiteralSchema(a, draw(st.booleans()))
            for a in draw(st.lists(st.sampled_from(atoms), max_size=2, unique=True))
        ]
        if draw(st.integers(0, 3)):
            pre.append(lit("h"))
        add = draw(st.lists(st.sampled_from(atoms), max_size=2, unique=True))
        delete = draw(st.lists(st.sampled_from(atoms), max_size=2, unique=True))
        overlap: bool = draw(st.booleans())
        if add and overlap:  # an atom both added and deleted: the add wins
            delete.append(add[0])
        actions[f"a{i}"] = (pre, add, delete)
    init = draw(st.sets(st.sampled_from(("h", *GUARDED))))
    goal = draw(st.lists(st.sampled_from(GUARDED), min_size=1, max_size=3, unique=True))
    task = guarded_task(actions, init, [(q, draw(st.booleans())) for q in goal])
    plan = draw(st.lists(st.sampled_from(sorted(actions)), min_size=1, max_size=10))
    return task, [(name, ()) for name in plan]


GuardedCase = tuple[Task, list[Step]]


def compiled_case(case: GuardedCase) -> tuple[CompiledTask, tuple[GroundAction, ...]]:
    task, steps = case
    compiled = CompiledTask(task)
    return compiled, compile_plan(compiled, parse_plan_text(plan_text(steps), "guarded.plan"))


def test_guarded_plans_equal_brute_force() -> None:
    methods: Counter[str] = Counter()

    @settings(max_examples=600, deadline=None, database=None)
    @given(guarded_cases())
    def run(case: GuardedCase) -> None:
        task, steps = case
        compiled, actions = compiled_case(case)
        # belief_limit 0 sends what the cheap stages leave to SAT; the default, to beliefs
        for semantics, limit in itertools.product(Semantics, (0, DEFAULT_BELIEF_LIMIT)):
            checker = AbstractChecker(compiled, semantics, conflict_budget=0, belief_limit=limit)
            for hidden in (frozenset(), frozenset({"h"}), frozenset({"h", "q0"})):
                lam = compiled.predicate_mask(hidden)
                got = checker.check(actions, lam)
                methods[got.method] += 1
                expected = reference_valid(task, steps, hidden, semantics is Semantics.STRICT)
                assert exact(got) == expected, (semantics, limit, sorted(hidden), got)

    run()
    # each exact stage decides a share of the cases (18 to 36 each in six runs of 600)
    assert methods["sat"] >= 5, methods
    assert methods["belief"] >= 5, methods


def test_correlated_atoms_need_the_exact_stage() -> None:
    # u (uncertain) adds q0 and q1; c (certain) adds q0 when q1 is false. The three-valued pass
    # sees q0 and q1 as unknown after both, yet q0 holds in every execution.
    actions: dict[str, Effects] = {
        "u": ([lit("h")], [atom("q0"), atom("q1")], []),
        "c": ([lit("q1", False)], [atom("q0")], []),
    }
    plan: list[Step] = [("u", ()), ("c", ())]
    cases = [
        ([("q0", False)], False),  # (not q0) is reached by no execution
        ([("q0", False), ("q1", False)], False),
        ([("q0", True)], True),
        ([("q0", True), ("q1", False)], True),  # u not applied, c applied
        ([("q1", True)], True),
    ]
    for goal, expected in cases:
        task = guarded_task(actions, set(), goal)
        compiled = CompiledTask(task)
        steps = compile_plan(compiled, parse_plan_text(plan_text(plan), "correlated.plan"))
        assert reference_valid(task, plan, frozenset({"h"}), strict=False) == expected
        checker = AbstractChecker(compiled, Semantics.NOOP, conflict_budget=0)
        got = checker.check(steps, compiled.predicate_mask(["h"]))
        assert exact(got) == expected, (goal, got)


# CNF formulas as plans: the SAT stage ---------------------------------------------------------
#
# tests/data/lattice/cnf/domain.pddl: ``choose ?v`` is uncertain once ``h`` is dropped and sets
# variable ``v``; ``sat-pos``/``sat-neg`` add clause atom ``(c ?k)`` when ``v`` has the polarity
# literal ``(v, k)`` needs. The goal asks every clause atom, so the plan is valid in ``M_{h}``
# exactly when the formula is satisfiable.

CNF = DATA / "lattice" / "cnf"


@functools.cache
def cnf_domain() -> Domain:
    return load_domain(CNF / "domain.pddl")


Clause = tuple[int, ...]  # DIMACS literals: +v / -v, variables from 1


def cnf_problem(n_vars: int, clauses: Sequence[Clause]) -> str:
    objects = [f"v{i}" for i in range(1, n_vars + 1)] + [f"k{j}" for j in range(len(clauses))]
    init = sorted(
        {
            f"({'pos' if lit > 0 else 'neg'} v{abs(lit)} k{j})"
            for j, c in enumerate(clauses)
            for lit in c
        }
    )
    goal = " ".join(f"(c k{j})" for j in range(len(clauses)))
    return (
        f"(define (problem cnf-1) (:domain cnf) (:objects {' '.join(objects)})\n"
        f"  (:init {' '.join(init)})\n  (:goal (and {goal})))\n"
    )


def cnf_plan(n_vars: int, clauses: Sequence[Clause], order: Sequence[int]) -> list[Step]:
    """The choose steps in ``order``, then one step per literal of each clause."""
    steps: list[Step] = [("choose", (f"v{v}",)) for v in order]
    for j, clause in enumerate(clauses):
        for lit in clause:
            steps.append(("sat-pos" if lit > 0 else "sat-neg", (f"v{abs(lit)}", f"k{j}")))
    assert sorted(order) == list(range(1, n_vars + 1))
    return steps


def satisfiable(n_vars: int, clauses: Sequence[Clause]) -> bool:
    for values in itertools.product((False, True), repeat=n_vars):
        if all(any(values[abs(lit) - 1] == (lit > 0) for lit in c) for c in clauses):
            return True
    return False


@dataclass
class CnfCase:
    task: Task
    compiled: CompiledTask
    steps: list[Step]

    def actions(self) -> tuple[GroundAction, ...]:
        return compile_plan(self.compiled, parse_plan_text(plan_text(self.steps), "cnf.plan"))


def plan_text(steps: Sequence[Step]) -> str:
    return "".join("(" + " ".join((name, *args)) + ")\n" for name, args in steps)


def cnf_case(n_vars: int, clauses: Sequence[Clause], order: Sequence[int]) -> CnfCase:
    """The task built from the loaded CNF domain and a problem made here (no parsing)."""
    literals = [(lit, j) for j, c in enumerate(clauses) for lit in c]
    problem = Problem(
        name="cnf-1",
        file="cnf-1.pddl",
        domain_name="cnf",
        objects={
            **{f"v{i}": "object" for i in range(1, n_vars + 1)},
            **{f"k{j}": "object" for j in range(len(clauses))},
        },
        init=frozenset(
            ("pos" if lit > 0 else "neg", f"v{abs(lit)}", f"k{j}") for lit, j in literals
        ),
        goal=tuple((("c", f"k{j}"), True) for j in range(len(clauses))),
        function_values={},
    )
    task = Task(cnf_domain(), problem)
    return CnfCase(task, CompiledTask(task), cnf_plan(n_vars, clauses, order))


@st.composite
def formulas(draw: st.DrawFn) -> tuple[int, list[Clause], list[int]]:
    n_vars = draw(st.integers(1, 6))
    literal = st.integers(1, n_vars).flatmap(lambda v: st.sampled_from((v, -v)))
    clauses = draw(
        st.lists(st.lists(literal, min_size=1, max_size=3, unique=True), min_size=1, max_size=12)
    )
    order = draw(st.permutations(range(1, n_vars + 1)))
    return n_vars, [tuple(c) for c in clauses], list(order)


def test_sat_stage_equals_brute_force_on_cnf_plans() -> None:
    methods: Counter[str] = Counter()
    answers: Counter[bool] = Counter()

    @settings(max_examples=150, deadline=None, database=None)
    @given(formulas())
    def run(formula: tuple[int, list[Clause], list[int]]) -> None:
        n_vars, clauses, order = formula
        case = cnf_case(n_vars, clauses, order)
        actions = case.actions()
        expected = satisfiable(n_vars, clauses)
        lam = case.compiled.predicate_mask(["h"])
        checker = AbstractChecker(case.compiled, Semantics.NOOP, conflict_budget=0, belief_limit=0)
        got = checker.check(actions, lam)
        methods[got.method] += 1
        answers[expected] += 1
        assert exact(got) == expected, (clauses, got)
        believed = AbstractChecker(case.compiled, Semantics.NOOP, conflict_budget=0)
        assert exact(believed.check(actions, lam)) == expected
        assert reference_valid(case.task, case.steps, frozenset({"h"}), strict=False) == expected
        assert exact(belief_check(checker, actions, lam)) == expected
        # the robot knows h (false initially): nothing is chosen, all variables are false
        all_false = all(any(lit < 0 for lit in c) for c in clauses)
        assert exact(checker.check(actions, 0)) == all_false
        # strict: the first choose step fails in the robot's model; with h dropped every choose
        # step applies, so all variables are true and any sat-neg step fails
        strict = AbstractChecker(case.compiled, Semantics.STRICT)
        no_negative = all(lit > 0 for c in clauses for lit in c)
        assert exact(strict.check(actions, lam)) == no_negative
        assert not exact(strict.check(actions, 0))

    run()
    assert methods["sat"] >= 10, methods  # the SAT stage decided a fair share of the cases
    assert answers[True] and answers[False], answers


def test_sat_decides_where_three_valued_and_witness_cannot() -> None:
    # (x1 or x2) and (not x1 or not x2): satisfiable, but applying every choice violates clause 2
    case = cnf_case(2, [(1, 2), (-1, -2)], [1, 2])
    got = AbstractChecker(case.compiled, Semantics.NOOP, belief_limit=0).check(
        case.actions(), case.compiled.predicate_mask(["h"])
    )
    assert (got.verdict, got.method) == (Verdict.VALID, "sat")
    # x1 and (not x1 or x2) and (not x2): unsatisfiable, and no goal atom is certainly false
    case = cnf_case(2, [(1,), (-1, 2), (-2,)], [1, 2])
    got = AbstractChecker(case.compiled, Semantics.NOOP, belief_limit=0).check(
        case.actions(), case.compiled.predicate_mask(["h"])
    )
    assert (got.verdict, got.method) == (Verdict.INVALID, "sat")
    assert got.reason


def pigeonhole(pigeons: int, holes: int) -> tuple[int, list[Clause]]:
    """PHP(p, h): unsatisfiable for p > h and hard for resolution (hence for CDCL)."""

    def var(i: int, j: int) -> int:
        return i * holes + j + 1

    clauses: list[Clause] = [tuple(var(i, j) for j in range(holes)) for i in range(pigeons)]
    for j in range(holes):
        for a, b in itertools.combinations(range(pigeons), 2):
            clauses.append((-var(a, j), -var(b, j)))
    return pigeons * holes, clauses


def test_conflict_budget_gives_undecided_and_zero_means_unlimited() -> None:
    n_vars, clauses = pigeonhole(7, 6)
    case = cnf_case(n_vars, clauses, list(range(1, n_vars + 1)))
    actions = case.actions()
    lam = case.compiled.predicate_mask(["h"])
    tight = AbstractChecker(case.compiled, Semantics.NOOP, conflict_budget=1).check(actions, lam)
    assert tight.verdict is Verdict.UNDECIDED, tight
    assert "budget" in tight.reason
    unlimited = AbstractChecker(case.compiled, Semantics.NOOP, conflict_budget=0).check(
        actions, lam
    )
    assert (unlimited.verdict, unlimited.method) == (Verdict.INVALID, "sat")
    # one pigeon less fits: satisfiable, found whatever the budget
    n_vars, clauses = pigeonhole(6, 6)
    case = cnf_case(n_vars, clauses, list(range(n_vars, 0, -1)))
    got = AbstractChecker(case.compiled, Semantics.NOOP, conflict_budget=0).check(
        case.actions(), case.compiled.predicate_mask(["h"])
    )
    assert got.verdict is Verdict.VALID


def test_lattice_command_reports_budget_exhaustion(tmp_path: Path) -> None:
    n_vars, clauses = pigeonhole(7, 6)
    problem, plan = tmp_path / "php.pddl", tmp_path / "php.plan"
    problem.write_text(cnf_problem(n_vars, clauses), encoding="utf-8")
    plan.write_text(plan_text(cnf_plan(n_vars, clauses, range(1, n_vars + 1))), encoding="utf-8")
    base = [
        "lattice",
        str(CNF / "domain.pddl"),
        str(problem),
        str(plan),
        "--abstract",
        "h",
        "--json",
    ]
    runner = CliRunner()
    tight = runner.invoke(cli, [*base, "--conflict-budget", "1"])
    assert tight.exit_code == 3, tight.output
    doc = json.loads(tight.stdout)
    assert [f["status"] for f in doc["foils"]] == ["undecided"]
    unlimited = runner.invoke(cli, [*base, "--conflict-budget", "0"])
    assert unlimited.exit_code == 1, unlimited.output  # valid in no node: 𝕄_min is empty
    doc = json.loads(unlimited.stdout)
    assert [f["status"] for f in doc["foils"]] == ["valid-in-no-node"]


def test_random_3sat_at_the_threshold_with_budget_zero_is_never_undecided() -> None:
    rng = random.Random(20180713)
    answers: Counter[bool] = Counter()
    for _ in range(25):
        n_vars = 10
        clauses = [
            tuple(rng.choice((v, -v)) for v in rng.sample(range(1, n_vars + 1), 3))
            for _ in range(43)  # clause/variable ratio ~4.3: about half are satisfiable
        ]
        order = rng.sample(range(1, n_vars + 1), n_vars)
        case = cnf_case(n_vars, clauses, order)
        got = AbstractChecker(case.compiled, Semantics.NOOP, conflict_budget=0).check(
            case.actions(), case.compiled.predicate_mask(["h"])
        )
        expected = satisfiable(n_vars, clauses)
        answers[expected] += 1
        assert exact(got) == expected, clauses
    assert answers[True] and answers[False], answers


# SEMANTICS.md §5: resolution is not additive ---------------------------------------------------


def additivity() -> tuple[CompiledTask, tuple[GroundAction, ...]]:
    task = load_task(ADDITIVITY / "domain.pddl", ADDITIVITY / "problem.pddl")
    compiled = CompiledTask(task)
    return compiled, compile_plan(compiled, read_plan(ADDITIVITY / "foil.plan"))


def test_section5_counterexample_noop() -> None:
    compiled, foil = additivity()
    checker = AbstractChecker(compiled, Semantics.NOOP)

    def valid(*dropped: str) -> bool:
        return exact(checker.check(foil, compiled.predicate_mask(dropped)))

    assert valid("p1", "p2")  # the top of the lattice over ℙ = {p1, p2}
    assert valid("p2")  # p1 revealed alone: b is still uncertain
    assert valid("p1")  # p2 revealed alone: a is still uncertain
    assert not valid()  # both revealed: the robot's model refutes the foil


def test_section5_counterexample_strict() -> None:
    compiled, foil = additivity()
    checker = AbstractChecker(compiled, Semantics.STRICT)

    def check(*dropped: str) -> ModelCheck:
        return checker.check(foil, compiled.predicate_mask(dropped))

    assert exact(check("p1", "p2"))
    revealed_p1 = check("p2")
    assert not exact(revealed_p1)
    assert "step 1" in revealed_p1.reason and "(p1)" in revealed_p1.reason
    assert not exact(check("p1"))  # p2 revealed: a applies, then step 2 b fails on (p2)
    assert "step 2" in check("p1").reason
    assert not exact(check())


@pytest.mark.parametrize(
    ("semantics", "expected"),
    [
        ("noop", {(): "invalid", ("p1",): "valid", ("p2",): "valid", ("p1", "p2"): "valid"}),
        ("strict", {(): "invalid", ("p1",): "invalid", ("p2",): "invalid", ("p1", "p2"): "valid"}),
    ],
)
def test_section5_counterexample_lattice_command(
    semantics: str, expected: dict[tuple[str, ...], str]
) -> None:
    foil = str(ADDITIVITY / "foil.plan")
    result = CliRunner().invoke(
        cli,
        [
            "lattice",
            str(ADDITIVITY / "domain.pddl"),
            str(ADDITIVITY / "problem.pddl"),
            foil,
            "--abstract",
            "p1,p2",
            "--semantics",
            semantics,
            "--json",
        ],
    )
    assert result.exit_code == 0, result.output
    doc = json.loads(result.stdout)
    assert doc["semantics"] == semantics
    assert doc["lattice"]["kind"] == "complete"
    assert doc["lattice"]["size"] == 4
    assert doc["lattice"]["listed"] is True
    assert sorted(tuple(sorted(n["unknown"])) for n in doc["nodes"]) == sorted(expected)
    table = {
        tuple(sorted(row["unknown"])): row["foils"][foil]["verdict"] for row in doc["validity"]
    }
    assert table == expected
    assert [f["status"] for f in doc["foils"]] == ["considered"]
    assert [sorted(m["unknown"]) for m in doc["minimal_abstraction_set"]] == [["p1", "p2"]]


def test_literals_requiring_an_atom_both_ways_are_projected_out() -> None:
    """``(and (q0) (not (q0)))`` never holds, but once ``q0`` is hidden both literals vanish
    (§2's projection, which is also what the abstract PDDL writer writes): the step is
    uncertain under ``noop`` and applies under ``strict``."""
    task = guarded_task(
        {"a": ([lit("q0"), lit("q0", False)], [atom("q1")], [])}, set(), [("q1", True)]
    )
    compiled = CompiledTask(task)
    actions = compile_plan(compiled, parse_plan_text("(a)\n", "both.plan"))
    for semantics in Semantics:
        checker = AbstractChecker(compiled, semantics)
        assert not checker.check(actions, 0).valid, semantics  # never applies concretely
        got = checker.check(actions, compiled.predicate_mask(["q0"]))
        assert got.valid, (semantics, got)
        expected = reference_valid(
            task, [("a", ())], frozenset({"q0"}), semantics is Semantics.STRICT
        )
        assert expected, semantics
