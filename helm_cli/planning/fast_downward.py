"""The robot's plan: Fast Downward (or another engine) through unified-planning's engine interface.

Fast Downward is GPL. It is an optional extra (``helm-cli[planners]``) and only ever runs as a
separate process: unified-planning's ``OneshotPlanner`` writes the task as PDDL, starts
``fast-downward.py`` in its own process group and kills that group on timeout. Nothing of it is
imported at module level, so the core of helm-cli never loads GPL code; without the extra every
caller gets :class:`PlannerMissing` (exit 2 with the ``pip install`` hint), never a traceback.
"""

from __future__ import annotations

import contextlib
import importlib.util
import os
import tempfile
import time
import warnings
from collections.abc import Iterator
from dataclasses import dataclass
from enum import Enum
from pathlib import Path
from typing import Any

from helm_cli.errors import HelmError, OptionError, SourceLocation

DEFAULT_PLANNER = "fast-downward"
# engine → its optimal counterpart in UP's factory, and what each one runs
OPTIMAL_ENGINES = {"fast-downward": "fast-downward-opt"}
CONFIGURATIONS = {"fast-downward": "lama-first", "fast-downward-opt": "astar(lmcut())"}
EXTRA_HINT = "install the optional planners: pip install 'helm-cli[planners]'"


class PlannerStatus(Enum):
    """What the planner said, independent of unified-planning's enum (which callers never see)."""

    SOLVED = "solved"  # a plan, no optimality claim
    SOLVED_OPTIMALLY = "solved-optimally"
    UNSOLVABLE = "unsolvable"  # proven: no plan exists
    NOT_FOUND = "not-found"  # the search ended without a plan and without a proof
    TIMEOUT = "timeout"
    MEMOUT = "memout"
    UNSUPPORTED = "unsupported"  # the planner refuses the problem's features
    ERROR = "error"  # the planner itself failed

    @property
    def solved(self) -> bool:
        return self in (PlannerStatus.SOLVED, PlannerStatus.SOLVED_OPTIMALLY)


@dataclass(frozen=True)
class PlanResult:
    """A planner run: the steps as helm-cli's plan reader reads them, ``(name arg ...)``."""

    status: PlannerStatus
    steps: tuple[str, ...]
    planner: str  # the UP engine name actually run
    configuration: str
    optimal: bool  # the engine guarantees optimality (when it finds a plan)
    seconds: float
    message: str = ""  # the tail of the planner's error output when it failed

    @property
    def solved(self) -> bool:
        return self.status.solved


class PlannerMissing(HelmError):
    """The planners extra is not installed: a setup problem, reported as bad input."""

    kind = "planner"


class PlannerInputError(HelmError):
    """unified-planning could not read the task, so no planner can be run on it."""

    kind = "planner"


def _up_status(name: str) -> PlannerStatus:
    return {
        "SOLVED_SATISFICING": PlannerStatus.SOLVED,
        "SOLVED_OPTIMALLY": PlannerStatus.SOLVED_OPTIMALLY,
        "UNSOLVABLE_PROVEN": PlannerStatus.UNSOLVABLE,
        "UNSOLVABLE_INCOMPLETELY": PlannerStatus.NOT_FOUND,
        "TIMEOUT": PlannerStatus.TIMEOUT,
        "MEMOUT": PlannerStatus.MEMOUT,
        "UNSUPPORTED_PROBLEM": PlannerStatus.UNSUPPORTED,
    }.get(name, PlannerStatus.ERROR)


def engine_name(planner: str, optimal: bool) -> str:
    """The UP engine to run: ``--optimal`` picks the optimal counterpart of ``planner``."""
    if not optimal:
        return planner
    if planner in OPTIMAL_ENGINES:
        return OPTIMAL_ENGINES[planner]
    if planner in OPTIMAL_ENGINES.values():
        return planner
    raise OptionError(
        f"no optimal configuration known for planner '{planner}'",
        None,
        f"--optimal works with: {', '.join(OPTIMAL_ENGINES)}; or name an optimal engine",
    )


def _environment(engine: str) -> Any:
    """UP's environment, after checking that the engine (and the GPL extra) is installed."""
    # find_spec, not import: helm-cli itself never imports the GPL package (UP's factory loads
    # the engine class; the planner runs in its own process)
    if engine.startswith("fast-downward") and importlib.util.find_spec("up_fast_downward") is None:
        raise PlannerMissing(
            "the planner 'fast-downward' is not installed (no module up_fast_downward)",
            None,
            EXTRA_HINT,
        )
    from unified_planning.shortcuts import get_environment

    env = get_environment()
    env.credits_stream = None  # UP prints credits on stdout otherwise: --json must stay clean
    if engine not in env.factory.engines:
        raise OptionError(
            f"unknown planner '{engine}'",
            None,
            f"installed engines: {', '.join(sorted(env.factory.engines)) or 'none'}; " + EXTRA_HINT,
        )
    return env


def _read_problem(domain_path: str | Path, problem_path: str | Path) -> Any:
    from unified_planning.io import PDDLReader

    try:
        return PDDLReader().parse_problem(str(domain_path), str(problem_path))
    except Exception as exc:  # UP's reader raises many kinds; each means "cannot plan on this"
        raise PlannerInputError(
            f"unified-planning cannot read the task: {type(exc).__name__}: {exc}",
            SourceLocation(str(problem_path)),
            "helm-cli's own checks accept it, so this is a limit of unified-planning's PDDL "
            "reader; run the planner on the files directly and pass the plan with --plan",
        ) from None


def _step_text(action_instance: Any) -> str:
    """UP keeps PDDL names but may change case; helm-cli's plan reader wants lower case."""
    args = [
        (p.object().name if p.is_object_exp() else str(p)).lower()
        for p in action_instance.actual_parameters
    ]
    return "(" + " ".join([action_instance.action.name.lower(), *args]) + ")"


def find_plan(
    domain_path: str | Path,
    problem_path: str | Path,
    *,
    optimal: bool = False,
    timeout: float | None = None,
    planner: str = DEFAULT_PLANNER,
) -> PlanResult:
    """Plan with ``planner`` (lama-first by default; ``optimal``: A* with LM-cut).

    ``timeout`` bounds the planner's process (UP kills its process group on expiry); reading the
    task into unified-planning comes before it and takes well under a second on IPC problems.
    """
    engine = engine_name(planner, optimal)
    env = _environment(engine)
    started = time.monotonic()
    problem = _read_problem(domain_path, problem_path)
    from unified_planning.shortcuts import OneshotPlanner

    with warnings.catch_warnings():
        # UP cannot tell whether FD supports fluent-valued action costs (woodworking); it does
        warnings.filterwarnings("ignore", message=".*cannot establish whether.*")
        with OneshotPlanner(name=engine) as solver, _private_working_directory():
            result = solver.solve(problem, timeout=timeout)
    seconds = time.monotonic() - started
    status = _up_status(result.status.name)
    guaranteed = bool(env.factory.engine(engine).satisfies(_optimally()))
    if status is PlannerStatus.SOLVED and guaranteed:
        status = PlannerStatus.SOLVED_OPTIMALLY  # UP says "satisficing" for tasks without metric
    steps: tuple[str, ...] = ()
    if status.solved and result.plan is not None:
        steps = tuple(_step_text(a) for a in result.plan.actions)
    message = ""
    if not status.solved:  # Fast Downward reports on stdout (UP's INFO log) as often as on stderr
        logs = " ".join(m.message for m in result.log_messages or ())
        message = " ".join(logs.split()[-30:])
    return PlanResult(
        status=status,
        steps=steps,
        planner=engine,
        configuration=CONFIGURATIONS.get(engine, engine),
        optimal=guaranteed,
        seconds=seconds,
        message=message,
    )


@contextlib.contextmanager
def _private_working_directory() -> Iterator[None]:
    """Fast Downward's driver writes its translation to ``output.sas`` in the working directory,
    and unified-planning starts it in ours: two planner runs from one folder (parallel bench or
    batch workers, two shells) clobber each other's file. Each run gets a folder of its own."""
    previous = os.getcwd()
    with tempfile.TemporaryDirectory(prefix="helm-cli-plan-") as folder:
        os.chdir(folder)
        try:
            yield
        finally:
            os.chdir(previous)


def _optimally() -> Any:
    from unified_planning.engines import OptimalityGuarantee

    return OptimalityGuarantee.SOLVED_OPTIMALLY
