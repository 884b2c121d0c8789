"""Explanation search against a brute-force reference on random STRIPS tasks (SEMANTICS.md §4-6).

The reference below shares nothing with helm-cli but the input dataclasses: it grounds the foils'
steps from the task's lifted schemas, decides validity in ``M_Λ`` by enumerating every resolution
of the non-deterministic choices as a set of frozenset states (SEMANTICS.md §2, read literally),
and enumerates every subset ``E`` of ℙ to find which explain the foils. From that it knows the
optimal cost, every subset-minimal explanation, and the costs of the k cheapest of them; each
search method must agree. The contract's §5 counterexample and the timeout behaviour close the
file.
"""

from __future__ import annotations

import os
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from itertools import combinations
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, assume, event, given, settings
from hypothesis import strategies as st
from strategies import RandomTask, random_tasks

from helm_cli.abstraction.consistency import Foil, minimal_abstraction_set
from helm_cli.abstraction.lattice import Lattice, Level
from helm_cli.compiling.compiled import CompiledTask
from helm_cli.costs import updates_costs
from helm_cli.loading.load import load_task
from helm_cli.loading.plans import read_plan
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
from helm_cli.search.astar import hitting_set_bound
from helm_cli.search.problem import ExplanationProblem, Pair, SearchResult, SearchStatus
from helm_cli.search.registry import METHODS
from helm_cli.search.tree import best_first
from helm_cli.semantics.abstract import AbstractChecker
from helm_cli.semantics.validation import Semantics

DATA = Path(__file__).resolve().parent / "data" / "explain"
OPTIMAL_METHODS = ("blind", "astar", "ihs")
ALL_RUNS = (("blind", ""), ("astar", ""), ("astar", "paper"), ("ihs", ""), ("greedy", ""))
# HELM_HYPOTHESIS_SCALE=20 turns the suite into a long bug hunt
SCALE = float(os.environ.get("HELM_HYPOTHESIS_SCALE", "1"))


def examples(n: int) -> int:
    return max(1, round(n * SCALE))


SETTINGS = settings(
    max_examples=examples(400),
    deadline=None,
    suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow],
)

# the reference ---------------------------------------------------------------------------------

Names = frozenset[str]
Literal = tuple[GroundAtom, bool]


@dataclass(frozen=True)
class RefStep:
    """A ground action read straight off its lifted schema."""

    text: str
    pre: tuple[Literal, ...]
    equalities_hold: bool
    add: frozenset[GroundAtom]
    delete: frozenset[GroundAtom]


def ref_ground(task: Task, name: str, args: Sequence[str]) -> RefStep:
    schema = task.domain.actions[name]
    binding = {p.name: a for p, a in zip(schema.params, args, strict=True)}

    def sub(predicate: str, terms: Iterable[str]) -> GroundAtom:
        return (predicate, *(binding.get(t, t) for t in terms))

    return RefStep(
        text=f"({' '.join((name, *args))})",
        pre=tuple((sub(x.atom.predicate, x.atom.args), x.positive) for x in schema.pre),
        equalities_hold=all(
            (binding.get(e.left, e.left) == binding.get(e.right, e.right)) == e.positive
            for e in schema.equalities
        ),
        add=frozenset(sub(a.predicate, a.args) for a in schema.add),
        delete=frozenset(sub(a.predicate, a.args) for a in schema.delete),
    )


def ref_valid(task: Task, steps: Sequence[RefStep], hidden: Names, strict: bool) -> bool:
    """Some resolution of the uncertain steps reaches the goal in ``M_hidden``."""

    def visible(atoms: Iterable[GroundAtom]) -> frozenset[GroundAtom]:
        return frozenset(a for a in atoms if a[0] not in hidden)

    def holds(state: frozenset[GroundAtom], literals: Iterable[Literal]) -> bool:
        return all((atom in state) == positive for atom, positive in literals)

    belief = {visible(task.problem.init)}
    for step in steps:
        pre = [(a, positive) for a, positive in step.pre if a[0] not in hidden]
        uncertain = any(a[0] in hidden for a, _ in step.pre)
        add, delete = visible(step.add), visible(step.delete)
        after: set[frozenset[GroundAtom]] = set()
        for state in belief:
            if not (step.equalities_hold and holds(state, pre)):
                if not strict:
                    after.add(state)  # noop: the state stays; strict: this execution fails
                continue
            after.add((state - delete) | add)  # adds win
            if uncertain and not strict:
                after.add(state)  # the concrete action may have been a no-op
        belief = after
    goal = [(a, positive) for a, positive in task.problem.goal if a[0] not in hidden]
    return any(holds(state, goal) for state in belief)


def ref_update_cost(task: Task, predicate: str) -> int:
    """Distinct model updates over ``predicate`` on the lifted domain (SEMANTICS.md §4)."""
    updates: set[tuple[object, ...]] = set()
    for schema in task.domain.actions.values():
        for lit in schema.pre:
            if lit.atom.predicate == predicate:
                updates.add((schema.name, "pre", lit.atom.args, lit.positive))
        for atom in schema.add:
            if atom.predicate == predicate:
                updates.add((schema.name, "add", atom.args))
        for atom in schema.delete:
            if atom.predicate == predicate:
                updates.add((schema.name, "del", atom.args))
    for atom, positive in task.problem.goal:
        if atom[0] == predicate:
            updates.add(("goal", atom, positive))
    return len(updates)


@dataclass(frozen=True)
class Truth:
    """Everything the brute force knows about one explanation problem."""

    explaining: frozenset[Names]
    minimal: frozenset[Names]
    costs: dict[str, float]

    def cost(self, names: Iterable[str]) -> float:
        return sum(self.costs[p] for p in names)

    @property
    def optimum(self) -> float:
        return min(self.cost(e) for e in self.minimal)

    def cheapest_costs(self, k: int) -> list[float]:
        return sorted(self.cost(e) for e in self.minimal)[:k]


@dataclass(frozen=True)
class Case:
    """A random task, its considered foils and 𝕄_min, as the test hands them to the searches."""

    random: RandomTask
    semantics: Semantics
    abstractable: tuple[str, ...]  # ℙ
    foils: tuple[tuple[RefStep, ...], ...]
    foil_steps: tuple[tuple[tuple[str, tuple[str, ...]], ...], ...]
    models: tuple[Names, ...]  # 𝕄_min
    costs: dict[str, float]
    nodes: tuple[Names, ...] = ()  # the lattice's nodes 𝕄_min was taken from
    drawn: tuple[tuple[tuple[str, tuple[str, ...]], ...], ...] = ()  # every foil, kept or not

    @property
    def task(self) -> Task:
        return self.random.task

    def __repr__(self) -> str:  # what Hypothesis prints for a failing example
        d, p = self.task.domain, self.task.problem
        arities = [(n, sig.arity) for n, sig in d.predicates.items()]
        lines = [f"Case({self.semantics.value}; predicates {arities}"]
        for a in d.actions.values():
            pre = [x.text() for x in a.pre] + [x.text() for x in a.equalities]
            lines.append(
                f"  action {a.name}{tuple(x.name for x in a.params)} pre {pre}"
                f" add {[x.as_tuple() for x in a.add]} del {[x.as_tuple() for x in a.delete]}"
            )
        lines.append(f"  init {sorted(p.init)} goal {list(p.goal)}")
        lines.append(f"  P {self.abstractable} costs {self.costs}")
        lines.append(f"  foils {[list(f) for f in self.foil_steps]}")
        lines.append(f"  M_min {[sorted(m) for m in self.models]}")
        lines.append(f"  lattice {[sorted(n) for n in self.nodes]})")
        return "\n".join(lines)

    def _repr_pretty_(self, printer: Any, cycle: bool) -> None:
        printer.text(repr(self))

    @property
    def strict(self) -> bool:
        return self.semantics is Semantics.STRICT

    def explains(self, revealed: Iterable[str]) -> bool:
        shown = frozenset(revealed)
        return all(
            not ref_valid(self.task, foil, model - shown, self.strict)
            for model in self.models
            for foil in self.foils
        )

    def truth(self) -> Truth:
        universe = sorted(frozenset().union(*self.models))
        explaining = frozenset(
            frozenset(subset)
            for size in range(len(universe) + 1)
            for subset in combinations(universe, size)
            if self.explains(subset)
        )
        minimal = frozenset(e for e in explaining if not any(f < e for f in explaining))
        return Truth(explaining, minimal, self.costs)

    def problem(self, timeout: float | None = None) -> ExplanationProblem:
        compiled = CompiledTask(self.task)
        foils = compile_foils(compiled, self.foil_steps)
        index = compiled.predicate_index
        return ExplanationProblem(
            AbstractChecker(compiled, self.semantics),
            foils,
            tuple(compiled.predicate_mask(m) for m in self.models),
            {index[p]: c for p, c in self.costs.items()},
            timeout,
        )

    def run(
        self, method: str, k: int = 1, heuristic: str = "", timeout: float | None = None
    ) -> SearchResult:
        return METHODS[method](self.problem(timeout), k, heuristic)


def compile_foils(
    compiled: CompiledTask, plans: Sequence[Sequence[tuple[str, tuple[str, ...]]]]
) -> tuple[Foil, ...]:
    return tuple(
        Foil(f"foil{i}", tuple(compiled.ground(name, args) for name, args in steps))
        for i, steps in enumerate(plans)
    )


@st.composite
def propositional_tasks(draw: st.DrawFn) -> RandomTask:
    """0-ary predicates only, more of them than :func:`random_tasks` has: richer interplay."""
    names = [f"q{i}" for i in range(draw(st.integers(2, 7)))]
    literals = st.dictionaries(st.sampled_from(names), st.booleans(), min_size=1, max_size=3)
    actions = {}
    for i in range(draw(st.integers(2, 5))):
        pre = draw(literals).items()
        add = draw(st.sets(st.sampled_from(names), max_size=2))
        delete = draw(st.sets(st.sampled_from(names), max_size=2))
        actions[f"b{i}"] = ActionSchema(
            name=f"b{i}",
            params=(),
            pre=tuple(LiteralSchema(AtomSchema(p, ()), positive) for p, positive in pre),
            equalities=(),
            add=tuple(AtomSchema(p, ()) for p in sorted(add)),
            delete=tuple(AtomSchema(p, ()) for p in sorted(delete)),
            cost=None,
            line=i,
        )
    init = frozenset((p,) for p in draw(st.sets(st.sampled_from(names))))
    goal = draw(literals).items()
    domain = Domain(
        name="propositional",
        file="<random>",
        requirements=frozenset(),
        parent={},
        constants={},
        predicates={p: PredicateSig(p, (), i) for i, p in enumerate(names)},
        functions={},
        actions=actions,
        uses_action_costs=False,
    )
    problem = Problem(
        name="propositional-problem",
        file="<random>",
        domain_name="propositional",
        objects={},
        init=init,
        goal=tuple(((p,), positive) for p, positive in goal),
        function_values={},
    )
    return RandomTask(Task(domain, problem), tuple((name, ()) for name in actions))


@st.composite
def cases(draw: st.DrawFn, levels: bool = False) -> Case:
    """Random task, ℙ, costs and foils; with ``levels``, 𝕄_min from random expertise levels."""
    rt = draw(st.one_of(random_tasks(max_predicates=5, max_actions=5), propositional_tasks()))
    task = rt.task
    names = task.domain.predicate_order
    abstractable = tuple(sorted(draw(st.sets(st.sampled_from(names), min_size=1)), key=names.index))
    top = frozenset(abstractable)
    semantics = draw(st.sampled_from(Semantics))
    strict = semantics is Semantics.STRICT
    if draw(st.booleans()):  # the `updates` cost model, by the reference count
        costs = {p: float(ref_update_cost(task, p)) for p in abstractable}
    else:  # user costs, zero now and then, fractional now and then
        values = st.sampled_from([0.0, 0.0, 0.5, 1.0, 1.0, 1.25, 2.0, 3.0])
        costs = {p: draw(values) for p in abstractable}
    index = st.integers(0, len(rt.ground) - 1)
    drawn = draw(st.lists(st.lists(index, min_size=1, max_size=6), min_size=1, max_size=4))
    foil_steps = [tuple(rt.ground[i] for i in plan) for plan in drawn]
    foils = [tuple(ref_ground(task, n, a) for n, a in steps) for steps in foil_steps]
    keep = [
        i
        for i, foil in enumerate(foils)
        if not ref_valid(task, foil, frozenset(), strict) and ref_valid(task, foil, top, strict)
    ]
    assume(keep)
    nodes = [top]
    if levels:  # a custom lattice without ℙ itself, built so that 𝕄_min often has several nodes
        below = [frozenset(c) for n in range(1, len(top)) for c in combinations(abstractable, n)]
        consistent = [n for n in below if all(ref_valid(task, foils[i], n, strict) for i in keep)]
        assume(consistent)
        nodes = draw(st.lists(st.sampled_from(consistent), min_size=1, max_size=4, unique=True))
        nodes += draw(st.lists(st.sampled_from(below), max_size=2))  # maybe inconsistent ones
    consistent = [n for n in nodes if all(ref_valid(task, foils[i], n, strict) for i in keep)]
    models = tuple(
        sorted({n for n in consistent if not any(n < m for m in consistent)}, key=sorted)
    )
    return Case(
        random=rt,
        semantics=semantics,
        abstractable=abstractable,
        foils=tuple(foils[i] for i in keep),
        foil_steps=tuple(foil_steps[i] for i in keep),
        models=models,
        costs=costs,
        nodes=tuple(nodes),
        drawn=tuple(foil_steps),
    )


# helpers ---------------------------------------------------------------------------------------


def found(result: SearchResult) -> list[Names]:
    return [frozenset(e.predicates) for e in result.explanations]


def check_costs_reported(case: Case, result: SearchResult) -> None:
    for e in result.explanations:
        assert e.cost == pytest.approx(sum(case.costs[p] for p in e.predicates))
        assert e.size == len(e.predicates) == len(set(e.predicates))
        assert set(e.predicates) <= set(case.abstractable)


def check_explains(case: Case, result: SearchResult) -> None:
    """Every returned set refutes every foil in every node of 𝕄_min, by the reference."""
    assert result.explanations, result
    for names in found(result):
        for model in case.models:
            for foil in case.foils:
                assert not ref_valid(case.task, foil, model - names, case.strict), (names, model)


def check_optimal_run(case: Case, truth: Truth, method: str, k: int) -> None:
    result = case.run(method, k)
    got = found(result)
    check_costs_reported(case, result)
    check_explains(case, result)
    assert result.status is SearchStatus.OPTIMAL, (method, k, result)
    assert len(got) == len(set(got)), (method, "an explanation is returned twice", got)
    assert all(e in truth.minimal for e in got), (method, "not subset-minimal", got, truth.minimal)
    costs = [e.cost for e in result.explanations]
    assert costs == sorted(costs), (method, "not in non-decreasing cost order", costs)
    assert costs == pytest.approx(truth.cheapest_costs(k)), (method, k, got, truth.minimal)
    if k >= len(truth.minimal):
        assert set(got) == truth.minimal, (method, got, truth.minimal)


# reference self-checks -------------------------------------------------------------------------


def test_reference_on_the_contract_counterexample() -> None:
    """The reference itself reproduces SEMANTICS.md §5 (so the comparisons below mean something)."""
    task = load_task(DATA / "counter-domain.pddl", DATA / "counter-problem.pddl")
    foil = [ref_ground(task, "a", ()), ref_ground(task, "b", ())]
    # the hidden predicates after revealing nothing, only p1, only p2
    top, p1_shown, p2_shown = frozenset({"p1", "p2"}), frozenset({"p2"}), frozenset({"p1"})
    for strict in (False, True):
        assert not ref_valid(task, foil, frozenset(), strict)
        assert ref_valid(task, foil, top, strict)
    assert ref_valid(task, foil, p1_shown, False) and ref_valid(task, foil, p2_shown, False)
    assert not ref_valid(task, foil, p1_shown, True) and not ref_valid(task, foil, p2_shown, True)


@given(cases())
@settings(SETTINGS, max_examples=examples(150))
def test_updates_cost_model_matches_reference(case: Case) -> None:
    assert updates_costs(case.task, case.abstractable) == {
        p: float(ref_update_cost(case.task, p)) for p in case.abstractable
    }


# optimal methods ---------------------------------------------------------------------------------


@given(cases(), st.integers(1, 4))
@SETTINGS
def test_optimal_methods_agree_with_brute_force(case: Case, k: int) -> None:
    truth = case.truth()
    assert frozenset(case.abstractable) in truth.explaining
    event(f"minimal explanations: {len(truth.minimal)}")
    event(f"optimal size: {min(len(e) for e in truth.minimal if truth.cost(e) == truth.optimum)}")
    event(f"zero-cost predicates: {sum(1 for c in case.costs.values() if c == 0)}")
    everything = 2 ** len(case.abstractable) + 1  # more than there can be minimal explanations
    for method in OPTIMAL_METHODS:
        check_optimal_run(case, truth, method, 1)
        check_optimal_run(case, truth, method, min(k, len(truth.minimal)))
        check_optimal_run(case, truth, method, everything)
        first = case.run(method)
        assert first.explanations[0].cost == pytest.approx(truth.optimum)
        assert first.lower_bound <= truth.optimum + 1e-9, (method, first.lower_bound)


@given(cases(levels=True))
@SETTINGS
def test_optimal_methods_on_several_minimal_models(case: Case) -> None:
    """𝕄_min from a random custom lattice: E must refute the foils in each of its nodes."""
    truth = case.truth()
    event(f"nodes in 𝕄_min: {len(case.models)}")
    event(f"minimal explanations: {len(truth.minimal)}")
    everything = 2 ** len(case.abstractable) + 1
    for method in OPTIMAL_METHODS:
        check_optimal_run(case, truth, method, 1)
        check_optimal_run(case, truth, method, everything)
    for method, heuristic in (("greedy", ""), ("astar", "paper")):
        result = case.run(method, 1, heuristic)
        check_explains(case, result)
        assert result.explanations[0].cost >= truth.optimum - 1e-9


@given(cases(levels=True))
@settings(SETTINGS, max_examples=examples(150))
def test_minimal_abstraction_set_matches_reference(case: Case) -> None:
    """The models the searches get in the CLI: 𝕄_min of a custom lattice, as the reference says."""
    compiled = CompiledTask(case.task)
    drawn = compile_foils(compiled, case.drawn)
    nodes = sorted({compiled.predicate_mask(n) for n in case.nodes})
    levels = (Level("robot", 0), *(Level(f"level{i}", m) for i, m in enumerate(nodes)))
    lattice = Lattice(compiled.predicate_mask(case.abstractable), levels)
    result = minimal_abstraction_set(lattice, AbstractChecker(compiled, case.semantics), drawn)
    kept = [f.name for f, steps in zip(drawn, case.drawn, strict=True) if steps in case.foil_steps]
    assert set(result.considered) == set(kept)
    assert set(result.minimal) == {compiled.predicate_mask(m) for m in case.models}


@given(st.one_of(cases(), cases(levels=True)))
@SETTINGS
def test_astar_default_heuristic_is_admissible(case: Case) -> None:
    """At every node of the search tree, h is at most the cheapest way to complete it."""
    truth = case.truth()
    problem = case.problem()
    compiled = problem.checker.compiled
    explaining = [compiled.predicate_mask(e) for e in truth.explaining]
    bits = problem.candidate_bits
    for size in range(len(bits) + 1):
        for positions in combinations(range(len(bits)), size):
            mask = sum(1 << bits[i] for i in positions)
            last = positions[-1] if positions else -1
            pairs = problem.unrefuted(mask)
            if not pairs:
                continue
            h = hitting_set_bound(problem, mask, last, pairs)
            later = sum(1 << b for b in bits[last + 1 :])
            completions = [
                problem.cost(e & ~mask)
                for e in explaining
                if e & mask == mask and not (e & ~mask & ~later)
            ]
            if completions:
                assert h <= min(completions) + 1e-9, (mask, last, h, completions)


# greedy and the paper's heuristic --------------------------------------------------------------


@given(cases())
@SETTINGS
def test_greedy_and_paper_heuristic_return_explanations(case: Case) -> None:
    truth = case.truth()
    greedy = case.run("greedy")
    check_explains(case, greedy)
    check_costs_reported(case, greedy)
    assert len(greedy.explanations) == 1
    assert greedy.explanations[0].cost >= truth.optimum - 1e-9
    # its final pass drops every predicate that is not needed, so the set is subset-minimal
    assert found(greedy)[0] in truth.minimal, (found(greedy), truth.minimal)
    assert greedy.status is not SearchStatus.UNDECIDED
    paper = case.run("astar", 1, "paper")
    check_explains(case, paper)
    check_costs_reported(case, paper)
    assert paper.explanations[0].cost >= truth.optimum - 1e-9


# timeouts ---------------------------------------------------------------------------------------


@given(cases())
@settings(SETTINGS, max_examples=examples(100))
def test_timeout_zero_returns_the_incumbent_promptly(case: Case) -> None:
    for method, heuristic in ALL_RUNS:
        for k in (1, 3):
            started = time.monotonic()
            result = case.run(method, k, heuristic, timeout=0)
            assert time.monotonic() - started < 2.0, method
            assert not result.optimal, (method, result)
            assert result.status is SearchStatus.FEASIBLE, (method, result)
            check_explains(case, result)
            check_costs_reported(case, result)


@given(cases(), st.sampled_from([1e-5, 1e-4, 1e-3]))
@settings(SETTINGS, max_examples=examples(100))
def test_tiny_timeouts_still_return_explanations(case: Case, timeout: float) -> None:
    truth = case.truth()
    for method, heuristic in ALL_RUNS:
        result = case.run(method, 2, heuristic, timeout=timeout)
        check_explains(case, result)
        if result.optimal:
            assert result.explanations[0].cost == pytest.approx(truth.optimum), method


@given(cases(), st.integers(1, 3))
@settings(SETTINGS, max_examples=examples(100))
def test_frontier_cap_stops_unproven_with_an_explanation(case: Case, cap: int) -> None:
    truth = case.truth()
    for heuristic in (zero, hitting_set_bound):
        result = best_first(case.problem(), 2, heuristic, "capped", max_frontier=cap)
        check_explains(case, result)
        if result.optimal:
            assert result.explanations[0].cost == pytest.approx(truth.optimum)
        else:
            assert result.status is SearchStatus.FEASIBLE


def zero(problem: ExplanationProblem, mask: int, last: int, pairs: Sequence[Pair]) -> float:
    return 0.0


def test_interrupt_returns_the_incumbent() -> None:
    case = counterexample(Semantics.NOOP)
    for method, heuristic in ALL_RUNS:
        problem = case.problem()
        problem.request_stop()
        result = METHODS[method](problem, 1, heuristic)
        assert result.status is SearchStatus.FEASIBLE, method
        assert found(result) == [frozenset({"p1", "p2"})], method


# the contract's counterexample (SEMANTICS.md §5) ------------------------------------------------


def counterexample(semantics: Semantics) -> Case:
    task = load_task(DATA / "counter-domain.pddl", DATA / "counter-problem.pddl")
    steps = tuple((s.name, s.args) for s in read_plan(DATA / "counter-foil.plan").steps)
    assert steps == (("a", ()), ("b", ()))
    return Case(
        random=RandomTask(task, steps),
        semantics=semantics,
        abstractable=("p1", "p2"),
        foils=(tuple(ref_ground(task, n, a) for n, a in steps),),
        foil_steps=(steps,),
        models=(frozenset({"p1", "p2"}),),
        costs={"p1": 1.0, "p2": 1.0},
    )


@pytest.mark.parametrize(("method", "heuristic"), ALL_RUNS)
def test_counterexample_noop_needs_both_predicates(method: str, heuristic: str) -> None:
    case = counterexample(Semantics.NOOP)
    assert case.truth().minimal == {frozenset({"p1", "p2"})}
    for k in (1, 5):
        result = case.run(method, k, heuristic)
        assert found(result) == [frozenset({"p1", "p2"})], (method, k)
        assert result.explanations[0].cost == 2


@pytest.mark.parametrize(("method", "heuristic"), ALL_RUNS)
def test_counterexample_strict_needs_one_predicate(method: str, heuristic: str) -> None:
    case = counterexample(Semantics.STRICT)
    singles = {frozenset({"p1"}), frozenset({"p2"})}
    assert case.truth().minimal == singles
    result = case.run(method, 1, heuristic)
    assert found(result)[0] in singles, method
    assert result.explanations[0].cost == 1
    if method in OPTIMAL_METHODS and not heuristic:
        assert result.optimal
        assert set(found(case.run(method, 5))) == singles
