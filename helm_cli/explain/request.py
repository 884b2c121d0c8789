"""One explain request, as the command and each batch line give it, and its full pipeline."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field

from helm_cli.abstraction.consistency import (
    AbstractionResult,
    Foil,
    minimal_abstraction_set,
)
from helm_cli.abstraction.lattice import Lattice, Level
from helm_cli.abstraction.setup import LatticeChoice, build_lattice, load_foils
from helm_cli.compiling.compiled import CompiledTask, compile_plan_file
from helm_cli.costs import COST_MODELS, read_cost_file
from helm_cli.errors import OptionError, SourceLocation
from helm_cli.explain.assembly import ExplainedSet, assemble
from helm_cli.loading.load import load_task
from helm_cli.search.problem import ExplanationProblem, SearchResult
from helm_cli.search.registry import HEURISTIC_NAMES, METHODS
from helm_cli.semantics.abstract import AbstractChecker
from helm_cli.semantics.validation import Semantics, ValidationResult, validate


@dataclass(frozen=True)
class ExplainRequest:
    domain: str
    problem: str
    foils: tuple[str, ...]
    plan: str | None = None
    lattice: LatticeChoice = field(default_factory=LatticeChoice)
    user: str | None = None
    method: str = "ihs"
    heuristic: str = ""
    k: int = 1
    semantics: str = "noop"
    cost_model: str = "updates"
    costs_file: str | None = None
    timeout: float | None = None
    conflict_budget: int = 100_000


@dataclass(frozen=True)
class ExplainReport:
    request: ExplainRequest
    predicates: tuple[str, ...]  # ℙ
    costs: dict[str, float]
    plan: ValidationResult | None
    abstraction: AbstractionResult
    models: tuple[tuple[str, tuple[str, ...]], ...]  # the user models explained to: (name, Λ)
    search: SearchResult | None
    explanations: tuple[ExplainedSet, ...]
    stopped: bool  # the timeout or an interrupt ended the search
    seconds: float
    user_model: tuple[str, tuple[str, ...]] | None = None  # --user LEVEL: (name, Λ)


class InvalidRobotPlan(OptionError):
    """The robot's own plan must be valid: explaining foils against a broken plan is meaningless."""


def run_explain(
    request: ExplainRequest,
    problem_hook: Callable[[ExplanationProblem], None] | None = None,
    *,
    on_phase: Callable[[str], None] | None = None,
) -> ExplainReport:
    """The whole pipeline; ``problem_hook`` sees the search problem first (the CLI's Ctrl-C
    and progress line), ``on_phase`` is told what is being done (the progress line)."""
    started = time.monotonic()
    phase = on_phase or (lambda text: None)
    if request.method not in METHODS:
        raise OptionError(
            f"unknown method '{request.method}'", None, f"choose one of: {', '.join(METHODS)}"
        )
    if request.semantics not in {s.value for s in Semantics}:
        raise OptionError(
            f"unknown semantics '{request.semantics}'", None, "choose one of: noop, strict"
        )
    if request.heuristic and request.heuristic not in HEURISTIC_NAMES:
        raise OptionError(
            f"unknown heuristic '{request.heuristic}'",
            None,
            f"choose one of: {', '.join(HEURISTIC_NAMES)}",
        )
    if request.timeout is not None and not request.timeout >= 0:
        raise OptionError(
            f"--timeout must be a non-negative number of seconds, got {request.timeout}",
            None,
            "e.g. --timeout 60; 0 means no limit (like --conflict-budget 0)",
        )
    if request.k < 1:
        raise OptionError(
            f"-k must be at least 1, got {request.k}",
            None,
            "-k N asks for the N cheapest minimal explanations; the default is 1",
        )
    if request.conflict_budget < 0:
        raise OptionError(
            f"--conflict-budget must be at least 0, got {request.conflict_budget}",
            None,
            "0 means no limit (like --timeout 0)",
        )
    if request.heuristic and request.method != "astar":
        raise OptionError(
            f"--heuristic only applies with --method astar, not {request.method}",
            None,
            "add --method astar, or drop --heuristic",
        )
    if not request.foils:
        raise OptionError("no foil given", None, "pass at least one foil plan file")
    semantics = Semantics(request.semantics)
    phase(f"loading {request.domain} and {request.problem}")
    compiled = CompiledTask(load_task(request.domain, request.problem))
    if request.plan is not None:
        phase(f"validating the robot's plan {request.plan}")
    plan_result = _robot_plan(compiled, request, semantics)
    lattice = build_lattice(compiled, request.lattice)
    names = compiled.predicate_names(lattice.predicates)
    costs = _costs(compiled, request, names)
    phase(f"loading {len(request.foils)} foil(s)")
    foils = load_foils(compiled, request.foils)
    checker = AbstractChecker(compiled, semantics, request.conflict_budget)
    phase("checking which user models could have proposed the foils")
    user_model = None
    if request.user is not None:
        abstraction, level = _for_user(lattice, checker, foils, request.user)
        user_model = (level.name, compiled.predicate_names(level.unknown))
    else:
        abstraction = minimal_abstraction_set(lattice, checker, foils)
    models = abstraction.minimal
    considered = tuple(f for f in foils if f.name in abstraction.considered)
    search = None
    explained: tuple[ExplainedSet, ...] = ()
    stopped = False
    if considered and models:
        index = {p: i for i, p in enumerate(compiled.predicates)}
        problem = ExplanationProblem(
            checker,
            considered,
            tuple(models),
            {index[p]: c for p, c in costs.items()},
            request.timeout or None,  # 0: no limit
        )
        if problem_hook is not None:
            problem_hook(problem)
        phase(f"searching ({request.method})")
        search = METHODS[request.method](problem, request.k, request.heuristic)
        stopped = problem.should_stop()
        phase("describing the explanations")
        explained = tuple(
            assemble(compiled, checker, considered, models, lattice, e) for e in search.explanations
        )
    return ExplainReport(
        request=request,
        predicates=names,
        costs=costs,
        plan=plan_result,
        abstraction=abstraction,
        models=tuple((lattice.name_of(m, compiled), compiled.predicate_names(m)) for m in models),
        search=search,
        explanations=explained,
        stopped=stopped,
        seconds=time.monotonic() - started,
        user_model=user_model,
    )


def _robot_plan(
    compiled: CompiledTask, request: ExplainRequest, semantics: Semantics
) -> ValidationResult | None:
    if request.plan is None:
        return None
    actions, declared_cost = compile_plan_file(compiled, request.plan)
    result = validate(compiled, actions, semantics, request.plan, declared_cost)
    if not result.valid:
        raise InvalidRobotPlan(
            f"the robot's plan is invalid: {result.reason()}",
            SourceLocation(request.plan),
            "run 'helm-cli validate' on it for the details",
        )
    return result


def _costs(
    compiled: CompiledTask, request: ExplainRequest, names: tuple[str, ...]
) -> dict[str, float]:
    if request.costs_file is not None:
        return read_cost_file(request.costs_file, compiled.task, names)
    model = COST_MODELS.get(request.cost_model)
    if model is None:
        raise OptionError(
            f"unknown cost model '{request.cost_model}'",
            None,
            f"choose one of: {', '.join(COST_MODELS)}",
        )
    return model(compiled.task, names)


def _for_user(
    lattice: Lattice, checker: AbstractChecker, foils: tuple[Foil, ...], user: str
) -> tuple[AbstractionResult, Level]:
    """𝕄_min for a user known to be at one level: the same exclusions, on a one-node lattice."""
    level = next((lv for lv in lattice.levels or () if lv.name == user), None)
    if level is None:
        known = ", ".join(lv.name for lv in lattice.levels or ()) or "none (use --lattice FILE)"
        raise OptionError(f"no expertise level '{user}'", None, f"levels: {known}")
    one_level = Lattice(level.unknown, (level,))
    return minimal_abstraction_set(one_level, checker, foils, user), level
