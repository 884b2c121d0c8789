"""ADL validity in abstract models (SEMANTICS.md §7) against a brute-force reference.

The reference reads §7 literally and shares nothing with helm-cli's compiled formulas: it
evaluates the lifted formulas of the task by recursion (quantifiers over the objects), keeps
states as frozensets of the visible ground atoms, decides "certainly true / false / unknown" by
enumerating every assignment of the hidden atoms a formula mentions (a fresh copy per
evaluation), and enumerates every resolution of the choices: under ``noop`` an action whose
precondition is unknown applies or not, and every effect whose condition is unknown fires or not,
independently; under ``strict`` a certainly false precondition ends the execution.

:class:`AbstractChecker` (Kleene pass, then SAT) and the belief tracker must both agree with it in
every node of the complete lattice of random small ADL tasks, and validity must be monotone.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterator, Sequence

from hypothesis import assume, event, given, settings
from strategies import RandomTask, Step, all_nodes, exact, plans, random_adl_tasks, random_steps

from helm_cli.compiling.compiled import CompiledTask, compile_plan
from helm_cli.loading.plans import parse_plan_text
from helm_cli.loading.task import (
    AtomFormula,
    AtomSchema,
    ConditionalEffect,
    Formula,
    GroundAtom,
    ImplyFormula,
    JunctionFormula,
    NotFormula,
    Task,
    TypedName,
)
from helm_cli.semantics.abstract import AbstractChecker
from helm_cli.semantics.beliefs import belief_check
from helm_cli.semantics.validation import Semantics, is_valid

State = frozenset[GroundAtom]


# the reference -------------------------------------------------------------------------------


def ground(atom: AtomSchema, binding: dict[str, str]) -> GroundAtom:
    return (atom.predicate, *(binding.get(t, t) for t in atom.args))


def bindings(
    task: Task, variables: Sequence[TypedName], binding: dict[str, str]
) -> Iterator[dict[str, str]]:
    """``binding`` extended by every choice of objects of the variables' types."""
    pools = [
        [
            o
            for o, t in {**task.domain.constants, **task.problem.objects}.items()
            if any(task.domain.is_subtype(t, want) for want in v.types)
        ]
        for v in variables
    ]
    for objs in itertools.product(*pools):
        yield {**binding, **dict(zip((v.name for v in variables), objs, strict=True))}


def evaluate(task: Task, f: Formula, binding: dict[str, str], true: frozenset[GroundAtom]) -> bool:
    if isinstance(f, AtomFormula):
        if f.equality:
            left, right = (binding.get(t, t) for t in f.atom.args)
            return left == right
        return ground(f.atom, binding) in true
    if isinstance(f, NotFormula):
        return not evaluate(task, f.argument, binding, true)
    if isinstance(f, JunctionFormula):
        values = (evaluate(task, g, binding, true) for g in f.operands)
        return all(values) if f.conjunction else any(values)
    if isinstance(f, ImplyFormula):
        return not evaluate(task, f.left, binding, true) or evaluate(task, f.right, binding, true)
    values = (evaluate(task, f.body, b, true) for b in bindings(task, f.variables, binding))
    return all(values) if f.universal else any(values)


def mentioned(task: Task, f: Formula, binding: dict[str, str]) -> Iterator[GroundAtom]:
    if isinstance(f, AtomFormula):
        if not f.equality:
            yield ground(f.atom, binding)
    elif isinstance(f, NotFormula):
        yield from mentioned(task, f.argument, binding)
    elif isinstance(f, JunctionFormula):
        for g in f.operands:
            yield from mentioned(task, g, binding)
    elif isinstance(f, ImplyFormula):
        yield from mentioned(task, f.left, binding)
        yield from mentioned(task, f.right, binding)
    else:
        for inner in bindings(task, f.variables, binding):
            yield from mentioned(task, f.body, inner)


def values(
    task: Task, f: Formula | None, binding: dict[str, str], state: State, hidden: frozenset[str]
) -> set[bool]:
    """{True}: certainly true; {False}: certainly false; both: unknown (over the hidden atoms)."""
    if f is None:
        return {True}
    unknown = sorted({a for a in mentioned(task, f, binding) if a[0] in hidden})
    out = set()
    for bits in itertools.product((False, True), repeat=len(unknown)):
        extra = frozenset(a for a, b in zip(unknown, bits, strict=True) if b)
        out.add(evaluate(task, f, binding, state | extra))
    return out


def precondition(task: Task, step: Step) -> tuple[Formula, dict[str, str]]:
    name, args = step
    schema = task.domain.actions[name]
    binding = dict(zip((p.name for p in schema.params), args, strict=True))
    parts: list[Formula] = [
        AtomFormula(lit.atom) if lit.positive else NotFormula(AtomFormula(lit.atom))
        for lit in schema.pre
    ]
    if schema.condition is not None:
        parts.append(schema.condition)
    return JunctionFormula(True, tuple(parts)), binding


def effects(
    task: Task, step: Step
) -> list[tuple[Formula | None, dict[str, str], ConditionalEffect]]:
    name, args = step
    schema = task.domain.actions[name]
    binding = dict(zip((p.name for p in schema.params), args, strict=True))
    out: list[tuple[Formula | None, dict[str, str], ConditionalEffect]] = [
        (None, binding, ConditionalEffect((), None, schema.add, schema.delete))
    ]
    for e in schema.effects:
        for inner in bindings(task, e.variables, binding):
            out.append((e.condition, inner, e))
    return out


def successors(
    task: Task, step: Step, state: State, hidden: frozenset[str], strict: bool
) -> Iterator[State]:
    pre, binding = precondition(task, step)
    holds = values(task, pre, binding, state, hidden)
    if holds == {False}:
        if not strict:
            yield state
        return
    if False in holds and not strict:
        yield state  # not applied
    choices = []
    for condition, inner, e in effects(task, step):
        fires = values(task, condition, inner, state, hidden)
        adds = frozenset(ground(a, inner) for a in e.add if a.predicate not in hidden)
        dels = frozenset(ground(a, inner) for a in e.delete if a.predicate not in hidden)
        options = [(adds, dels)] if True in fires else []
        if False in fires:
            options.append((frozenset(), frozenset()))
        choices.append(options)
    for picked in itertools.product(*choices):
        added = frozenset().union(*(a for a, _ in picked))
        deleted = frozenset().union(*(d for _, d in picked))
        yield (state - deleted) | added


def reference_valid(task: Task, plan: Sequence[Step], hidden: frozenset[str], strict: bool) -> bool:
    states = {frozenset(a for a in task.problem.init if a[0] not in hidden)}
    for step in plan:
        states = {s for state in states for s in successors(task, step, state, hidden, strict)}
    goal_parts: list[Formula] = [
        AtomFormula(AtomSchema(a[0], a[1:]))
        if pos
        else NotFormula(AtomFormula(AtomSchema(a[0], a[1:])))
        for a, pos in task.problem.goal
    ]
    if task.problem.goal_condition is not None:
        goal_parts.append(task.problem.goal_condition)
    goal = JunctionFormula(True, tuple(goal_parts))
    return any(True in values(task, goal, {}, s, hidden) for s in states)


# properties ----------------------------------------------------------------------------------


@settings(max_examples=300, deadline=None)
@given(random_adl_tasks(), plans)
def test_adl_checker_and_beliefs_equal_brute_force_in_every_node(
    rt: RandomTask, indices: list[int]
) -> None:
    compiled = rt.compiled()
    actions = rt.plan(compiled, indices)
    steps = random_steps(rt, indices)
    # the one place where §2 and §7 read differently: a step whose literals require an atom both
    # ways (`(not (p ?v))` and `(p o0)` at ?v = o0). §2 projects the literals out, as the
    # abstract PDDL writer does, so the step may apply once p is hidden; this reference reads
    # the conjunction as one formula (never true). test_abstract_semantics pins down §2's reading.
    assume(not any(a.pre_pos & a.pre_neg for a in actions))
    for semantics in Semantics:
        strict = semantics is Semantics.STRICT
        checker = AbstractChecker(compiled, semantics)
        for hidden in all_nodes(compiled.predicates):
            lam = compiled.predicate_mask(hidden)
            expected = reference_valid(rt.task, steps, hidden, strict)
            got = checker.check(actions, lam)
            event(f"{semantics.value}: decided by {got.method}")
            assert exact(got) == expected, (semantics, sorted(hidden), got)
            assert exact(belief_check(checker, actions, lam)) == expected, (semantics, hidden)
            if not expected:
                assert got.reason
        # the concrete model is plain validation
        assert exact(checker.check(actions, 0)) == is_valid(compiled, actions, semantics)


@settings(max_examples=150, deadline=None)
@given(random_adl_tasks(), plans)
def test_adl_validity_is_monotone(rt: RandomTask, indices: list[int]) -> None:
    compiled = rt.compiled()
    actions = rt.plan(compiled, indices)
    full = compiled.predicate_mask(compiled.predicates)
    nodes = list(range(full + 1))
    for semantics in Semantics:
        checker = AbstractChecker(compiled, semantics)
        valid = {lam: exact(checker.check(actions, lam)) for lam in nodes}
        for low, high in itertools.product(nodes, nodes):
            if low & high == low and valid[low]:
                assert valid[high], (semantics, low, high)


# corner cases of §7, written as PDDL ---------------------------------------------------------

CORNER_DOMAIN = """
(define (domain corner)
  (:requirements :adl)
  (:predicates (p) (q) (g) (h))
  (:action taut :parameters () :precondition (or (p) (not (p))) :effect (g))
  (:action same :parameters () :precondition (q) :effect (when (q) (g)))
  (:action nested :parameters ()
    :effect (forall (?x) (when (and (p) (q)) (and (h) (g))))))
"""
CORNER_PROBLEM = """
(define (problem corner-1) (:domain corner) (:objects a) (:init) (:goal (and (g))))
"""


def corner(tmp_path, plan: str) -> tuple[CompiledTask, tuple]:  # type: ignore[no-untyped-def]
    from helm_cli.loading.load import load_task

    (tmp_path / "d.pddl").write_text(CORNER_DOMAIN)
    (tmp_path / "p.pddl").write_text(CORNER_PROBLEM)
    compiled = CompiledTask(load_task(tmp_path / "d.pddl", tmp_path / "p.pddl"))
    return compiled, compile_plan(compiled, parse_plan_text(plan, "corner.plan"))


def test_a_tautology_is_certainly_true_under_strict(tmp_path) -> None:  # type: ignore[no-untyped-def]
    """(or p (not p)) with p dropped: Kleene says unknown, the step still certainly applies."""
    compiled, actions = corner(tmp_path, "(taut)\n")
    lam = compiled.predicate_mask(["p"])
    for semantics in Semantics:
        check = AbstractChecker(compiled, semantics).check(actions, lam)
        assert check.valid, (semantics, check)


def test_precondition_and_effect_condition_are_independent(tmp_path) -> None:  # type: ignore[no-untyped-def]
    """§7: 'same' with q dropped may apply without g: with g dropped too... here g stays visible:
    the plan is valid (some execution fires g), and g alone is not certain: the goal (not g)
    is reachable as well."""
    compiled, actions = corner(tmp_path, "(same)\n")
    lam = compiled.predicate_mask(["q"])
    for semantics in Semantics:
        assert AbstractChecker(compiled, semantics).check(actions, lam).valid
    assert not AbstractChecker(compiled, Semantics.STRICT).check(actions, 0).valid
