"""Hypothesis strategies: random small STRIPS tasks and plans, built straight from the dataclasses.

Predicates are 0- or 1-ary over a handful of untyped objects; action schemas have at most one
parameter, positive and negative preconditions, and add and delete effects that may overlap.
"""

from __future__ import annotations

from dataclasses import dataclass

from hypothesis import strategies as st

from helm_cli.compiling.compiled import CompiledTask, GroundAction
from helm_cli.loading.task import (
    ActionSchema,
    AtomSchema,
    Domain,
    EqualitySchema,
    LiteralSchema,
    PredicateSig,
    Problem,
    Task,
    TypedName,
)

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
