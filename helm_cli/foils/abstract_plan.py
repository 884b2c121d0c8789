"""Foils as plans a user would make: Fast Downward in the deterministic projection of a node.

The user at node ``Λ`` plans in their own model. Its ``strict`` projection (every literal over
``Λ`` dropped, :func:`~helm_cli.abstraction.writer.write_abstract`) is a classical task, so the
robot's planner solves it; a plan of the projection of any ``Λ' ⊆ Λ`` is valid in ``M_Λ'`` under
both semantics (apply every step) and so, by monotonicity, in ``M_Λ``. The ones that fail in the
robot's model are foils. One planner run per node: ``Λ`` itself first, then seeded random
sub-models of it (each predicate of ``Λ`` kept unknown with probability 1/2), three per wanted
foil and at least six; the robot's own model is never planned in (its plans are valid).
"""

from __future__ import annotations

import random
import tempfile
from collections.abc import Iterator
from pathlib import Path

from helm_cli.abstraction.writer import write_abstract
from helm_cli.compiling.compiled import bits, compile_plan
from helm_cli.foils.candidates import Candidate, FoilContext
from helm_cli.loading.plans import parse_plan_text
from helm_cli.planning.fast_downward import CONFIGURATIONS, find_plan
from helm_cli.semantics.validation import Semantics

NODES_PER_FOIL = 3
MIN_NODES = 6


def planning_nodes(context: FoilContext, rng: random.Random) -> Iterator[int]:
    """``Λ``, then distinct seeded sub-models of it, bounded; nodes whose projected goal is
    empty are passed over (their plan is the empty plan, which is no foil)."""
    budget = max(MIN_NODES, NODES_PER_FOIL * context.n)
    singles = [1 << i for i in bits(context.node)]
    seen: set[int] = set()
    planned = 0
    node = context.node
    for _ in range(8 * budget):  # redraws of a seen node are cheap; bound them too
        if planned == budget:
            return
        if node not in seen:
            seen.add(node)
            if node and context.compiled.goal_predicates & ~node:
                planned += 1
                yield node
        node = sum(single for single in singles if rng.random() < 0.5)


def abstract_plans(context: FoilContext, rng: random.Random) -> Iterator[Candidate]:
    compiled = context.compiled
    task = compiled.task
    options = context.planner
    configuration = CONFIGURATIONS.get(options.planner, options.planner)
    with tempfile.TemporaryDirectory(prefix="helm-foils-") as folder:
        for count, node in enumerate(planning_nodes(context, rng), start=1):
            hidden = compiled.predicate_names(node)
            label = "{" + ", ".join(hidden) + "}"
            files = write_abstract(task, hidden, Semantics.STRICT, f"node {label}")
            domain_path = Path(folder) / f"domain-{count}.pddl"
            problem_path = Path(folder) / f"problem-{count}.pddl"
            domain_path.write_text(files.domain, encoding="utf-8")
            problem_path.write_text(files.problem, encoding="utf-8")
            result = find_plan(
                domain_path, problem_path, timeout=options.timeout, planner=options.planner
            )
            if not result.solved:
                continue
            body = "".join(step + "\n" for step in result.steps)
            actions = compile_plan(compiled, parse_plan_text(body, f"<plan in node {label}>"))
            source = (
                f"{result.planner} {configuration} plan in the strict projection of the node "
                f"it was made in ({len(actions)} steps)"
            )
            yield Candidate(actions, "abstract-plan", "plan", node, source)
