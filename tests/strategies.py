"""Hypothesis strategies: random small STRIPS and ADL tasks and plans, built from the dataclasses.

Predicates are 0- or 1-ary over a handful of untyped objects; action schemas have at most one
parameter, positive and negative preconditions, and add and delete effects that may overlap.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, replace

from hypothesis import strategies as st

from helm_cli.compiling.compiled import CompiledTask, GroundAction
from helm_cli.loading.task import (
    ActionSchema,
    AtomFormula,
    AtomSchema,
    ConditionalEffect,
    Domain,
    EqualitySchema,
    Formula,
    ImplyFormula,
    JunctionFormula,
    LiteralSchema,
    NotFormula,
    PredicateSig,
    Problem,
    QuantifiedFormula,
    Task,
    TypedName,
)
from helm_cli.semantics.abstract import ModelCheck, Verdict

OBJECTS = ("o0", "o1")


@dataclass(frozen=True)
class RandomTask:
    task: Task
    ground: tuple[tuple[str, tuple[str, ...]], ...]  # every ground action (name, args)

    def compiled(self) -> CompiledTask:
        return CompiledTask(self.task)

    def plan(self, compiled: CompiledTask, indices: list[int]) -> tuple[GroundAction, ...]:
        return tuple(compiled.ground(*self.ground[i % len(self.ground)]) for i in indices)


def _atoms(arity: dict[str, int], var: str | None) -> list[AtomSchema]:
    out = []
    for p, n in arity.items():
        if n == 0:
            out.append(AtomSchema(p, ()))
        else:
            out.extend(AtomSchema(p, (o,)) for o in OBJECTS)
            if var is not None:
                out.append(AtomSchema(p, (var,)))
    return out


@st.composite
def random_tasks(
    draw: st.DrawFn, max_predicates: int = 4, max_actions: int = 4, equality: bool = True
) -> RandomTask:
    n_preds = draw(st.integers(1, max_predicates))
    arity = {f"p{i}": draw(st.integers(0, 1)) for i in range(n_preds)}
    predicates = {
        p: PredicateSig(p, tuple(TypedName("x") for _ in range(n)), i)
        for i, (p, n) in enumerate(arity.items())
    }
    actions: dict[str, ActionSchema] = {}
    for i in range(draw(st.integers(1, max_actions))):
        has_param = draw(st.booleans())
        var = "?v" if has_param else None
        atoms = _atoms(arity, var)
        pre_atoms = draw(st.lists(st.sampled_from(atoms), max_size=3, unique=True))
        pre = tuple(LiteralSchema(a, draw(st.booleans())) for a in pre_atoms)
        add = tuple(draw(st.lists(st.sampled_from(atoms), max_size=2, unique=True)))
        delete = tuple(draw(st.lists(st.sampled_from(atoms), max_size=2, unique=True)))
        equalities: tuple[EqualitySchema, ...] = ()
        if equality and has_param and draw(st.booleans()):
            equalities = (EqualitySchema("?v", "o0", draw(st.booleans())),)
        actions[f"a{i}"] = ActionSchema(
            name=f"a{i}",
            params=(TypedName("?v"),) if has_param else (),
            pre=pre,
            equalities=equalities,
            add=add,
            delete=delete,
            cost=None,
            line=i,
        )
    ground_atoms = [a.as_tuple() for a in _atoms(arity, None)]
    init = frozenset(
        draw(st.lists(st.sampled_from(ground_atoms), max_size=len(ground_atoms), unique=True))
    )
    goal_atoms = draw(st.lists(st.sampled_from(ground_atoms), min_size=1, max_size=2, unique=True))
    goal = tuple((a, draw(st.booleans())) for a in goal_atoms)
    domain = Domain(
        name="random",
        file="<random>",
        requirements=frozenset(),
        parent={},
        constants={},
        predicates=predicates,
        functions={},
        actions=actions,
        uses_action_costs=False,
    )
    problem = Problem(
        name="random-problem",
        file="<random>",
        domain_name="random",
        objects=dict.fromkeys(OBJECTS, "object"),
        init=init,
        goal=goal,
        function_values={},
    )
    ground = tuple(
        (name, (o,)) if schema.params else (name, ())
        for name, schema in actions.items()
        for o in (OBJECTS if schema.params else ("",))
    )
    return RandomTask(Task(domain, problem), ground)


plans = st.lists(st.integers(0, 1000), min_size=0, max_size=8)

Step = tuple[str, tuple[str, ...]]  # (action name, arguments)


def random_steps(rt: RandomTask, indices: list[int]) -> list[Step]:
    """The steps ``RandomTask.plan`` compiles, as names for the brute-force references."""
    return [rt.ground[i % len(rt.ground)] for i in indices]


def all_nodes(predicates: Sequence[str]) -> Iterator[frozenset[str]]:
    """Every set of hidden predicates, smallest first."""
    for size in range(len(predicates) + 1):
        for combo in itertools.combinations(predicates, size):
            yield frozenset(combo)


def exact(check: ModelCheck) -> bool:
    """The verdict of a check that must have been decided."""
    assert check.verdict is not Verdict.UNDECIDED, check
    return check.valid


# ADL: formulas, quantifiers and conditional effects (SEMANTICS.md §7) -------------------------


def _formulas(
    atoms: list[AtomSchema], variables: tuple[str, ...], depth: int
) -> st.SearchStrategy[Formula]:
    """Random formulas over ``atoms``; quantifiers bind a fresh variable over OBJECTS, whose
    atoms join the pool below them (a 1-ary predicate over the bound variable)."""
    leaf = st.sampled_from(atoms).map(AtomFormula)
    if depth == 0:
        return leaf

    def quantified(draw: st.DrawFn) -> Formula:
        var = f"?q{len(variables)}"
        unary = sorted({a.predicate for a in atoms if len(a.args) == 1})
        inner_atoms = atoms + [AtomSchema(p, (var,)) for p in unary]
        body = draw(_formulas(inner_atoms, (*variables, var), depth - 1))
        if draw(st.booleans()):  # an equality with the bound variable
            body = JunctionFormula(
                draw(st.booleans()), (AtomFormula(AtomSchema("=", (var, "o0"))), body)
            )
        return QuantifiedFormula(draw(st.booleans()), (TypedName(var),), body)

    sub = _formulas(atoms, variables, depth - 1)
    return st.one_of(
        leaf,
        leaf,
        sub.map(NotFormula),
        st.tuples(st.booleans(), st.lists(sub, min_size=1, max_size=3)).map(
            lambda t: JunctionFormula(t[0], tuple(t[1]))
        ),
        st.tuples(sub, sub).map(lambda t: ImplyFormula(*t)),
        st.composite(lambda draw: quantified(draw))(),
    )


@st.composite
def random_adl_tasks(draw: st.DrawFn, max_predicates: int = 3, max_actions: int = 3) -> RandomTask:
    """Small ADL tasks: each action may have a formula precondition (beside its literals) and
    conditional effects, possibly under ``forall``, with nested conditions; the goal may be a
    formula. Tautologies like (or p (not p)) occur often with so few atoms."""
    base = draw(random_tasks(max_predicates, max_actions, equality=False))
    domain, problem = base.task.domain, base.task.problem
    arity = {p: s.arity for p, s in domain.predicates.items()}
    actions: dict[str, ActionSchema] = {}
    for name, schema in domain.actions.items():
        var = "?v" if schema.params else None
        atoms = _atoms(arity, var)
        condition = draw(st.none() | _formulas(atoms, (), 2))
        effects: list[ConditionalEffect] = []
        for _ in range(draw(st.integers(0, 2))):
            bound: tuple[TypedName, ...] = ()
            pool = atoms
            if draw(st.booleans()):
                bound = (TypedName("?u"),)
                pool = atoms + [AtomSchema(p, ("?u",)) for p, n in arity.items() if n == 1]
            effect_condition = draw(st.none() | _formulas(pool, (), 1))
            add = tuple(draw(st.lists(st.sampled_from(pool), max_size=2, unique=True)))
            delete = tuple(draw(st.lists(st.sampled_from(pool), max_size=2, unique=True)))
            effects.append(ConditionalEffect(bound, effect_condition, add, delete))
        actions[name] = replace(schema, condition=condition, effects=tuple(effects))
    ground_atoms = _atoms(arity, None)
    goal_condition = draw(st.none() | _formulas(ground_atoms, (), 2))
    task = Task(replace(domain, actions=actions), replace(problem, goal_condition=goal_condition))
    return RandomTask(task, base.ground)
