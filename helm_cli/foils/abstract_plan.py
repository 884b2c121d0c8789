"""Foils as plans a user would make: Fast Downward in the deterministic projection of a node.

The user at node ``Λ`` plans in their own model. Its ``strict`` projection (every literal over
``Λ`` dropped, :func:`~helm_cli.abstraction.writer.write_abstract`) is a classical task, so the
robot's planner solves it. Two seeded variations give distinct plans, and each keeps the plan
valid in ``M_Λ`` (the checker still decides every candidate):

* the **node** planned in: ``Λ`` first, then sub-models ``Λ' ⊆ Λ`` (each predicate of ``Λ`` kept
  unknown with probability 1/2). A plan of ``M_Λ'`` is valid there under both semantics (apply
  every step), so by monotonicity in ``M_Λ``;
* the **goal**: goal literals over ``Λ`` are invisible in ``M_Λ``, so each is kept with
  probability 1/2 (those visible in ``M_Λ`` always stay): a plan that reaches only some of them
  in ``M_Λ'`` still reaches all of ``G|Λ`` in ``M_Λ``.

One planner run per distinct (node, goal) pair, three per wanted foil and at least six; pairs
whose projected goal is empty (their plan is the empty plan, no foil) and the robot's own model
(its plans are valid) are never planned.
"""

from __future__ import annotations

import dataclasses
import random
import tempfile
from collections.abc import Iterator
from pathlib import Path

from helm_cli.abstraction.writer import write_abstract
from helm_cli.compiling.compiled import compile_plan
from helm_cli.compiling.masks import bits
from helm_cli.foils.candidates import Candidate, FoilContext
from helm_cli.loading.plans import parse_plan_text
from helm_cli.loading.task import Domain, Task
from helm_cli.planning.fast_downward import CONFIGURATIONS, find_plan
from helm_cli.semantics.validation import Semantics

RUNS_PER_FOIL = 3
MIN_RUNS = 6
REDRAWS = 8  # draws per planner run allowed to find a new pair


def planning_targets(
    context: FoilContext, rng: random.Random
) -> Iterator[tuple[int, tuple[int, ...]]]:
    """Distinct (node, kept goal literal indices) pairs, ``(Λ, all)`` first, bounded."""
    budget = max(MIN_RUNS, RUNS_PER_FOIL * context.n)
    compiled = context.compiled
    goal = compiled.task.problem.goal
    singles = [1 << i for i in bits(context.node)]
    goal_bits = [1 << compiled.predicate_index[atom[0]] for atom, _ in goal]
    hidden_goal = [i for i, bit in enumerate(goal_bits) if bit & context.node]
    seen: set[tuple[int, tuple[int, ...]]] = set()
    planned = 0
    node, kept = context.node, tuple(range(len(goal)))
    for _ in range(REDRAWS * budget):
        if planned == budget:
            return
        visible_goal = any(not goal_bits[i] & node for i in kept)
        if node and visible_goal and (node, kept) not in seen:
            planned += 1
            yield node, kept
        seen.add((node, kept))
        node = sum(single for single in singles if rng.random() < 0.5)
        dropped = {i for i in hidden_goal if rng.random() < 0.5}
        kept = tuple(i for i in range(len(goal)) if i not in dropped)


def _with_effects(task: Task, hidden: frozenset[str]) -> Domain:
    """The domain without the actions whose every effect is projected out: no plan needs them,
    and unified-planning writes them without ``:effect``, which Fast Downward rejects."""
    actions = {
        name: schema
        for name, schema in task.domain.actions.items()
        if any(a.predicate not in hidden for a in (*schema.add, *schema.delete))
    }
    return dataclasses.replace(task.domain, actions=actions)


def abstract_plans(context: FoilContext, rng: random.Random) -> Iterator[Candidate]:
    compiled = context.compiled
    task = compiled.task
    goal = task.problem.goal
    options = context.planner
    configuration = CONFIGURATIONS.get(options.planner, options.planner)
    with tempfile.TemporaryDirectory(prefix="helm-foils-") as folder:
        for count, (node, kept) in enumerate(planning_targets(context, rng), start=1):
            hidden = compiled.predicate_names(node)
            label = "{" + ", ".join(hidden) + "}"
            problem = dataclasses.replace(task.problem, goal=tuple(goal[i] for i in kept))
            domain = _with_effects(task, frozenset(hidden))
            files = write_abstract(Task(domain, problem), hidden, Semantics.STRICT, label)
            domain_path = Path(folder) / f"domain-{count}.pddl"
            problem_path = Path(folder) / f"problem-{count}.pddl"
            domain_path.write_text(files.domain, encoding="utf-8")
            problem_path.write_text(files.problem, encoding="utf-8")
            result = find_plan(
                domain_path, problem_path, timeout=options.timeout, planner=options.planner
            )
            context.runs.add(result.status.value)
            if not result.solved:
                continue
            body = "".join(step + "\n" for step in result.steps)
            actions = compile_plan(compiled, parse_plan_text(body, f"<plan in node {label}>"))
            goals = (
                "all goal literals"
                if len(kept) == len(goal)
                else (f"{len(kept)} of the {len(goal)} goal literals")
            )
            source = (
                f"{result.planner} {configuration} plan in the strict projection of the node "
                f"it was made in, for {goals} ({len(actions)} steps)"
            )
            yield Candidate(actions, "abstract-plan", "plan", node, source)
