"""The shipped input sources: robot plans from ``helm_cli.planning``, foils from ``helm_cli.foils``.

Robot plans are looked up first in ``--plans DIR`` (stored plans, ``DOMAIN/PROBLEM.plan``), then
in the output folder's cache (``DIR/plans``, written by an earlier run), and only then made by
Fast Downward (lama-first, through unified-planning; the GPL ``planners`` extra, in its own
process) and cached. Foils come from the foils library's seeded ``perturb`` generator: each is
invalid in the robot's model and valid at the top of the lattice. (``abstract-plan`` would run
the planner once per candidate: too slow for a 15-minute table of 360 problem-size pairs.)
"""

from __future__ import annotations

import importlib.util
import os
from pathlib import Path

from helm_cli.benchmarks.inputs import FoilBatch, RobotPlan, plan_file_name
from helm_cli.compiling.compiled import CompiledTask
from helm_cli.loading.plans import Plan
from helm_cli.semantics.abstract import AbstractChecker

FOIL_GENERATOR = "perturb"


def planner_available() -> bool:
    return importlib.util.find_spec("up_fast_downward") is not None


def cached_plan(
    domain_file: Path, problem_file: Path, stored: Path | None, cache: Path
) -> RobotPlan | None:
    name = plan_file_name(domain_file, problem_file)
    if stored is not None and (stored / name).is_file():
        return RobotPlan(stored / name, "stored", 0.0)
    if (cache / name).is_file():
        return RobotPlan(cache / name, "cache", 0.0)
    return None


def planner_plan(
    domain_file: Path, problem_file: Path, stored: Path | None, cache: Path, timeout: float
) -> RobotPlan:
    found = cached_plan(domain_file, problem_file, stored, cache)
    if found is not None:
        return found
    from helm_cli.planning.fast_downward import find_plan

    result = find_plan(domain_file, problem_file, timeout=timeout)
    if not result.solved:
        message = f"planner: {result.status.value}" + (
            f" ({result.message})" if result.message else ""
        )
        return RobotPlan(None, "planner", result.seconds, message)
    path = cache / plan_file_name(domain_file, problem_file)
    path.parent.mkdir(parents=True, exist_ok=True)
    header = f"; robot plan: {result.planner} ({result.configuration}), {result.seconds:.2f} s\n"
    temporary = path.with_suffix(f".tmp{os.getpid()}")
    temporary.write_text(header + "".join(s + "\n" for s in result.steps), encoding="utf-8")
    os.replace(temporary, path)  # atomic: a killed run never leaves half a plan in the cache
    return RobotPlan(path, "planner", result.seconds)


def library_foils(
    compiled: CompiledTask,
    robot: Plan,
    checker: AbstractChecker,
    top: int,
    n: int,
    seed: int,
) -> FoilBatch:
    from helm_cli.foils.generate import generate_foils

    generation = generate_foils(
        compiled, robot, checker, top, n, seed, FOIL_GENERATOR, node_label="top"
    )
    return FoilBatch(
        foils=tuple(f.actions for f in generation.foils),
        texts=tuple(f.text() for f in generation.foils),
        tried=generation.tried,
        message=(
            f"{generation.generator}: {generation.tried} candidates, "
            f"{generation.valid_in_concrete} valid in the robot's model, "
            f"{generation.invalid_at_node} invalid at the top, {generation.undecided} undecided"
        ),
    )
