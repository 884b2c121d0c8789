"""Property test: bitmask progression equals a frozenset reference on random small STRIPS tasks.

Tasks are built directly from the dataclasses in :mod:`helm_cli.loading.task`: a few 0-2-ary
predicates over a few objects (and maybe a domain constant), a few action schemas with positive and
negative preconditions, optional (in)equality preconditions, and add/delete effects that often
overlap. Plans are random sequences of ground actions, applicable or not.

The reference below is PDDL's definition read literally: a step is applicable when its positive
precondition atoms are in the state, its negative ones are not and its equalities hold; applying it
gives ``(state - delete) | add`` (adds win over deletes). Under ``noop`` an inapplicable step leaves
the state as it is; under ``strict`` it makes the plan invalid.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from itertools import product

from hypothesis import event, given, settings
from hypothesis import strategies as st

from helm_cli.compiling.compiled import CompiledTask, GroundAction, compile_plan
from helm_cli.loading.plans import Plan, PlanStep
from helm_cli.loading.task import (
    ROOT_TYPE,
    ActionSchema,
    AtomSchema,
    CostTerm,
    Domain,
    EqualitySchema,
    GroundAtom,
    LiteralSchema,
    PredicateSig,
    Problem,
    Task,
    TypedName,
    literal_text,
)
from helm_cli.semantics.validation import PlanStatus, Semantics, is_valid, validate

Step = tuple[str, tuple[str, ...]]

# strategies ----------------------------------------------------------------------------------


class Case:
    """A random task and plan; a plain class so Hypothesis prints the short form below."""

    def __init__(self, task: Task, plan: tuple[Step, ...]) -> None:
        self.task = task
        self.plan = plan

    def __repr__(self) -> str:
        d, p = self.task.domain, self.task.problem
        lines = [f"constants={dict(d.constants)} objects={list(p.objects)}"]
        lines += [
            "  (" + " ".join((s.name, *(x.name for x in s.params))) + ")"
            for s in d.predicates.values()
        ]
        for a in d.actions.values():
            params = " ".join(x.name for x in a.params)
            lines.append(
                f"  action {a.name}({params})"
                f" pre={[x.text() for x in a.pre] + [x.text() for x in a.equalities]}"
                f" add={[x.as_tuple() for x in a.add]} del={[x.as_tuple() for x in a.delete]}"
                f" cost={a.cost}"
            )
        lines.append(f"  init={sorted(p.init)} goal={list(p.goal)}")
        lines.append(f"  plan={list(self.plan)}")
        return "\n".join(lines)


@st.composite
def cases(draw: st.DrawFn) -> Case:
    objects = [f"o{i}" for i in range(draw(st.integers(1, 3)))]
    constants = ["c0"] if draw(st.booleans()) else []
    names = objects + constants
    arities = draw(st.lists(st.integers(0, 2), min_size=1, max_size=4))
    predicates = {
        f"p{i}": PredicateSig(f"p{i}", tuple(TypedName(f"?a{j}") for j in range(n)), i + 1)
        for i, n in enumerate(arities)
    }
    uses_costs = draw(st.booleans())

    def atoms(terms: list[str]) -> st.SearchStrategy[AtomSchema] | None:
        """Atom schemas over ``terms``; only 0-ary predicates when there are no terms."""
        usable = sorted(p for p, sig in predicates.items() if terms or sig.arity == 0)
        if not usable:
            return None

        def over(p: str) -> st.SearchStrategy[AtomSchema]:
            args = st.tuples(*[st.sampled_from(terms)] * predicates[p].arity)
            return st.builds(AtomSchema, st.just(p), args)

        return st.sampled_from(usable).flatmap(over)

    actions: dict[str, ActionSchema] = {}
    for i in range(draw(st.integers(1, 3))):
        params = [f"?x{j}" for j in range(draw(st.integers(0, 2)))]
        terms = params + constants
        atom = atoms(terms)
        pre: list[LiteralSchema] = []
        add: list[AtomSchema] = []
        delete: list[AtomSchema] = []
        equalities: list[EqualitySchema] = []
        if atom is not None:
            pre = draw(st.lists(st.builds(LiteralSchema, atom, st.booleans()), max_size=3))
            add = draw(st.lists(atom, max_size=3))
            delete = draw(st.lists(atom, max_size=2))
        if terms:
            term = st.sampled_from(terms)
            equality = st.builds(EqualitySchema, term, term, st.booleans())
            equalities = draw(st.lists(equality, max_size=1))
        overlap: bool = draw(st.booleans())
        if add and overlap:  # delete one of the added atom schemas too
            delete.append(draw(st.sampled_from(add)))
        cost = CostTerm(constant=float(draw(st.integers(0, 3)))) if draw(st.booleans()) else None
        actions[f"a{i}"] = ActionSchema(
            name=f"a{i}",
            params=tuple(TypedName(p) for p in params),
            pre=tuple(pre),
            equalities=tuple(equalities),
            add=tuple(add),
            delete=tuple(delete),
            cost=cost,
            line=i + 1,
        )
    domain = Domain(
        name="random",
        file="random.pddl",
        requirements=frozenset({":strips", ":negative-preconditions", ":equality"}),
        parent={},
        constants=dict.fromkeys(constants, ROOT_TYPE),
        predicates=predicates,
        functions={"total-cost": 0} if uses_costs else {},
        actions=actions,
        uses_action_costs=uses_costs,
    )
    ground_atoms = [
        (p, *args) for p, sig in predicates.items() for args in product(names, repeat=sig.arity)
    ]
    init = draw(st.sets(st.sampled_from(ground_atoms)))
    goal = draw(
        st.lists(st.tuples(st.sampled_from(ground_atoms), st.booleans()), max_size=3, unique=True)
    )
    problem = Problem(
        name="random-1",
        file="random-1.pddl",
        domain_name="random",
        objects=dict.fromkeys(objects, ROOT_TYPE),
        init=frozenset(init),
        goal=tuple(goal),
        function_values={},
    )
    step = st.sampled_from(sorted(actions)).flatmap(
        lambda a: st.tuples(st.just(a), st.tuples(*[st.sampled_from(names)] * actions[a].arity))
    )
    plan = draw(st.lists(step, max_size=8))
    return Case(Task(domain, problem), tuple(plan))


# the reference -------------------------------------------------------------------------------


@dataclass(frozen=True)
class Reference:
    valid: bool
    final: frozenset[GroundAtom]
    failures: tuple[tuple[int, frozenset[str]], ...]  # 1-based step, unmet precondition texts
    unmet_goals: frozenset[str]
    cost: float


def reference(task: Task, plan: Sequence[Step], strict: bool) -> Reference:
    state = frozenset(task.problem.init)
    failures: list[tuple[int, frozenset[str]]] = []
    cost = 0.0  # the plan's cost as written: every step counts, applied or not
    for name, _ in plan:
        schema = task.domain.actions[name]
        if task.domain.uses_action_costs:
            cost += (schema.cost.constant or 0.0) if schema.cost else 0.0
        else:
            cost += 1.0
    for index, (name, args) in enumerate(plan, start=1):
        schema = task.domain.actions[name]
        binding = dict(zip((p.name for p in schema.params), args, strict=True))

        def term(t: str, binding: dict[str, str] = binding) -> str:
            return binding.get(t, t)

        def ground(atom: AtomSchema) -> GroundAtom:
            return (atom.predicate, *map(term, atom.args))

        unmet = {
            literal_text(ground(lit.atom), lit.positive)
            for lit in schema.pre
            if (ground(lit.atom) in state) != lit.positive
        }
        for e in schema.equalities:
            if (term(e.left) == term(e.right)) != e.positive:
                inner = f"(= {term(e.left)} {term(e.right)})"
                unmet.add(inner if e.positive else f"(not {inner})")
        if not unmet:
            state = (state - {ground(a) for a in schema.delete}) | {ground(a) for a in schema.add}
            continue
        failures.append((index, frozenset(unmet)))
        if strict:
            return Reference(False, state, tuple(failures), frozenset(), cost)
    unmet_goals = frozenset(
        literal_text(atom, positive)
        for atom, positive in task.problem.goal
        if (atom in state) != positive
    )
    return Reference(not unmet_goals, state, tuple(failures), unmet_goals, cost)


def final_state(
    compiled: CompiledTask, actions: Sequence[GroundAction], strict: bool
) -> frozenset[GroundAtom]:
    """The state the compiled masks reach: ``(s & keep) | add`` for each applicable step."""
    state = compiled.init
    for a in actions:
        if a.applicable(state):
            state = (state & a.keep) | a.add
        elif strict:
            break
    return frozenset(compiled.atoms_in(state))


# the property --------------------------------------------------------------------------------


@settings(max_examples=200, deadline=None)
@given(cases())
def test_bitmask_progression_matches_frozenset_reference(case: Case) -> None:
    task = case.task
    compiled = CompiledTask(task)
    plan = Plan("random.plan", tuple(PlanStep(n, a, i, 1) for i, (n, a) in enumerate(case.plan, 1)))
    actions = compile_plan(compiled, plan)
    event(f"a step adds and deletes one atom: {any(a.add & a.delete for a in actions)}")
    for semantics in Semantics:
        strict = semantics is Semantics.STRICT
        ref = reference(task, case.plan, strict)
        event(f"{semantics.value}: {'valid' if ref.valid else 'invalid'}")
        assert is_valid(compiled, actions, semantics) == ref.valid, semantics
        result = validate(compiled, actions, semantics)
        assert result.valid == ref.valid, semantics
        assert result.status is (PlanStatus.VALID if ref.valid else PlanStatus.INVALID)
        assert result.length == len(case.plan)
        assert final_state(compiled, actions, strict) == ref.final, semantics
        assert frozenset(result.unmet_goals) == ref.unmet_goals, semantics
        got = result.first_failure
        first = (got.step, frozenset(got.unmet)) if got is not None else None
        assert first == (ref.failures[0] if ref.failures else None), semantics
        if strict:
            assert result.noop_steps == ()
        else:
            assert tuple(f.step for f in result.noop_steps) == tuple(i for i, _ in ref.failures)
            assert [(f.step, frozenset(f.unmet)) for f in result.noop_steps] == list(ref.failures)
        assert result.cost == ref.cost, semantics
