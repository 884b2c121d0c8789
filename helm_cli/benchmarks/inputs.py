"""Where a run's inputs come from: the robot's plan and the foils, behind two small seams.

The runner only sees :data:`PlanSource` and :data:`FoilSource` callables, so the suite, the
tables and the tests do not depend on which planner or generator made the inputs. The shipped
sources are the project's own libraries: ``helm_cli.planning`` (Fast Downward through
unified-planning, the ``planners`` extra) and ``helm_cli.foils`` (seeded perturbation of the
robot's plan). Both are imported only when a plan or foil is actually made.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from helm_cli.compiling.compiled import CompiledTask, GroundAction
from helm_cli.loading.plans import Plan
from helm_cli.semantics.abstract import AbstractChecker


@dataclass(frozen=True)
class RobotPlan:
    path: Path | None  # None: no plan (the message says why)
    source: str  # "stored" (--plans), "cache" (DIR/plans from an earlier run) or "planner"
    seconds: float
    message: str = ""


@dataclass(frozen=True)
class FoilBatch:
    foils: tuple[tuple[GroundAction, ...], ...]
    texts: tuple[str, ...]  # each foil as an IPC plan file, with its provenance comment
    tried: int  # candidates generated
    message: str = ""


# (domain file, problem file, stored plans folder or None, cache folder, planner timeout)
PlanSource = Callable[[Path, Path, Path | None, Path, float], RobotPlan]
# (compiled task, the robot's plan as read, checker, top node Λ = ℙ, how many, seed)
FoilSource = Callable[[CompiledTask, Plan, AbstractChecker, int, int, int], FoilBatch]


def plan_file_name(domain_file: Path, problem_file: Path) -> str:
    return f"{domain_file.parent.name}/{problem_file.stem}.plan"
