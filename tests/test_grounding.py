"""Full grounding equals a naive relaxed-reachability fixpoint over every type-correct binding."""

from __future__ import annotations

from itertools import product
from pathlib import Path

import pytest
from hypothesis import given, settings

from helm_cli.compiling.compiled import CompiledTask
from helm_cli.compiling.grounding import ground_all
from helm_cli.loading.load import load_task
from helm_cli.loading.task import GroundAtom, Task
from tests.strategies import RandomTask, random_tasks


def naive_grounding(task: Task) -> tuple[set[tuple[str, tuple[str, ...]]], set[GroundAtom]]:
    """Enumerate every binding each round until no new atom appears (no indexes, no seeding)."""
    static = task.static_predicates
    reachable: set[GroundAtom] = set(task.problem.init)
    actions: set[tuple[str, tuple[str, ...]]] = set()
    changed = True
    while changed:
        changed = False
        for schema in task.domain.actions.values():
            domains = [task.objects_of_type(p.types) for p in schema.params]
            for args in product(*domains):
                binding = dict(zip((p.name for p in schema.params), args, strict=True))

                def sub(terms: tuple[str, ...], b: dict[str, str] = binding) -> tuple[str, ...]:
                    return tuple(b.get(t, t) for t in terms)

                if any(
                    (sub((e.left,))[0] == sub((e.right,))[0]) != e.positive
                    for e in schema.equalities
                ):
                    continue
                ok = True
                for lit in schema.pre:
                    atom = (lit.atom.predicate, *sub(lit.atom.args))
                    if lit.positive and atom not in reachable:
                        ok = False
                    if (
                        not lit.positive
                        and lit.atom.predicate in static
                        and atom in task.problem.init
                    ):
                        ok = False
                if not ok:
                    continue
                actions.add((schema.name, args))
                for add in schema.add:
                    atom = (add.predicate, *sub(add.args))
                    if atom not in reachable:
                        reachable.add(atom)
                        changed = True
    return actions, reachable


def _check(task: Task) -> None:
    grounding = ground_all(CompiledTask(task))
    expected_actions, expected_atoms = naive_grounding(task)
    assert {(a.name, a.args) for a in grounding.actions} == expected_actions
    assert set(grounding.reachable_atoms) == expected_atoms
    assert len(grounding.actions) == len(expected_actions)  # no duplicates


@settings(max_examples=200, deadline=None)
@given(random_tasks())
def test_grounding_equals_naive_fixpoint_on_random_tasks(random_task: RandomTask) -> None:
    _check(random_task.task)


@pytest.mark.parametrize(
    ("domain", "problem"),
    [
        ("rovers", "p01"),
        ("barman", "pfile01-001"),
        ("woodworking", "p01"),
        ("satellite", "p01-pfile1"),
    ],
)
def test_grounding_equals_naive_fixpoint_on_ipc(ipc: Path, domain: str, problem: str) -> None:
    _check(load_task(ipc / domain / "domain.pddl", ipc / domain / f"{problem}.pddl"))


def test_every_step_of_a_valid_plan_is_grounded(ipc: Path) -> None:
    from helm_cli.compiling.compiled import compile_plan
    from helm_cli.loading.plans import read_plan
    from tests.conftest import PLANS

    task = load_task(ipc / "rovers" / "domain.pddl", ipc / "rovers" / "p03.pddl")
    compiled = CompiledTask(task)
    grounded = {(a.name, a.args) for a in ground_all(compiled).actions}
    plan = compile_plan(compiled, read_plan(PLANS / "rovers" / "p03.plan"))
    assert {(a.name, a.args) for a in plan} <= grounded
