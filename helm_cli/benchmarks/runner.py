"""Run a suite: per problem, the robot's plan, ℙ, the foils, then every (|F|, method) run.

One problem is one unit of work (a worker process with ``--jobs``): its task is loaded once, its
foils generated once (the largest |F|; smaller |F| take a prefix), and every method then gets a
fresh :class:`AbstractChecker`, so no method profits from another's caches. Seeds are derived
from ``--seed`` and the problem's name, never from the order of work, so the records do not
depend on ``--jobs``.
"""

from __future__ import annotations

import gc
import hashlib
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from time import perf_counter

from helm_cli.abstraction.consistency import Foil, FoilStatus, minimal_abstraction_set
from helm_cli.abstraction.lattice import complete_lattice
from helm_cli.abstraction.predicates import random_predicates
from helm_cli.benchmarks.inputs import FoilBatch, FoilSource, PlanSource
from helm_cli.benchmarks.records import Phases, RunRecord, RunStatus
from helm_cli.benchmarks.suites import ProblemRef, Suite
from helm_cli.compiling.compiled import CompiledTask, GroundAction, compile_plan
from helm_cli.costs import updates_costs
from helm_cli.executors import ExecutorSpec, open_executor
from helm_cli.loading.load import load_task
from helm_cli.loading.plans import Plan, read_plan
from helm_cli.search.problem import ExplanationProblem, SearchStatus
from helm_cli.search.registry import METHODS
from helm_cli.semantics.abstract import AbstractChecker
from helm_cli.semantics.validation import Semantics, is_valid, validate

PREDICATE_DRAWS = 3  # seeded draws of ℙ tried until the generator finds max |F| foils


@dataclass(frozen=True)
class BenchConfig:
    suite: Suite
    foil_sizes: tuple[int, ...]
    methods: tuple[tuple[str, str], ...]
    timeout: float  # seconds per search; 0 means no limit (as explain's --timeout 0)
    seed: int
    out: Path
    plan_source: PlanSource
    foil_source: FoilSource
    plans: Path | None = None  # stored robot plans, DOMAIN/PROBLEM.plan, used where they exist
    plan_timeout: float = 60.0
    semantics: str = "noop"


@dataclass(frozen=True)
class ProblemJob:
    ref: ProblemRef
    config: BenchConfig


def derive_seed(seed: int, ref: ProblemRef, purpose: str, attempt: int = 0) -> int:
    """A 32-bit seed from the run's seed and the problem's name (stable across processes)."""
    text = f"{seed}:{ref.domain}:{ref.problem}:{purpose}:{attempt}"
    return int.from_bytes(hashlib.sha256(text.encode()).digest()[:4], "big")


@dataclass(frozen=True)
class _Inputs:
    """What every run of one problem shares."""

    ref: ProblemRef
    plan_file: str
    plan_source: str
    predicate_seed: int
    predicates: tuple[str, ...]
    predicates_cost: float
    foil_seed: int
    foil_files: tuple[str, ...]
    loading: float
    foils_seconds: float


def run_problem(job: ProblemJob) -> tuple[RunRecord, ...]:
    ref, config = job.ref, job.config
    started = perf_counter()
    plan = config.plan_source(
        ref.domain_file, ref.problem_file, config.plans, config.out / "plans", config.plan_timeout
    )
    planning = perf_counter() - started
    started = perf_counter()
    compiled = CompiledTask(load_task(ref.domain_file, ref.problem_file))
    robot_plan = read_plan(plan.path) if plan.path is not None else Plan("", ())
    robot = compile_plan(compiled, robot_plan)
    semantics = Semantics(config.semantics)
    if plan.path is not None and not is_valid(compiled, robot, semantics):
        reason = validate(compiled, robot, semantics).reason()
        plan = replace(
            plan, path=None, message=f"the robot's plan {plan.path} is invalid: {reason}"
        )
    _warm_up()
    loading = perf_counter() - started
    largest = max(config.foil_sizes)
    started = perf_counter()
    batch = FoilBatch((), (), 0, plan.message)
    names: tuple[str, ...] = ()
    predicate_seed = foil_seed = 0
    for attempt in range(PREDICATE_DRAWS if plan.path is not None else 0):
        predicate_seed = derive_seed(config.seed, ref, "predicates", attempt)
        foil_seed = derive_seed(config.seed, ref, "foils", attempt)
        names = random_predicates(compiled.task.domain, config.suite.fraction, predicate_seed)
        top = compiled.predicate_mask(names)
        checker = AbstractChecker(compiled, semantics)
        batch = config.foil_source(compiled, robot_plan, checker, top, largest, foil_seed)
        if len(batch.foils) >= largest:
            break
    generating = perf_counter() - started
    foil_files = _write_foils(config.out, ref, batch)
    costs = updates_costs(compiled.task, names)
    shared = _Inputs(
        ref=ref,
        plan_file=str(plan.path) if plan.path is not None else "",
        plan_source=plan.source,
        predicate_seed=predicate_seed,
        predicates=names,
        predicates_cost=sum(costs.values()),
        foil_seed=foil_seed,
        foil_files=foil_files,
        loading=loading,
        foils_seconds=planning + generating,
    )
    records: list[RunRecord] = []
    _settle_heap()
    for size in config.foil_sizes:
        for method, heuristic in config.methods:
            if plan.path is None or len(batch.foils) < size:
                status = RunStatus.NO_PLAN if plan.path is None else RunStatus.NO_FOILS
                message = plan.message or (
                    f"only {len(batch.foils)} foil(s) after {batch.tried} candidates"
                    f" ({batch.message})"
                )
                records.append(_record(shared, size, method, heuristic, status, message))
                continue
            records.append(
                _run_method(
                    shared, compiled, semantics, batch.foils[:size], method, heuristic, config
                )
            )
    gc.unfreeze()
    return tuple(records)


def _settle_heap() -> None:
    """Collect the garbage of loading and planning (parse trees are full of cycles) before the
    timed runs, and keep what survives out of the collector's view until the problem is done: a
    full collection of that heap takes 150-400 ms here, and would otherwise land inside whichever
    run happened to be timed (``timeit`` turns the collector off for the same reason)."""
    gc.collect()
    gc.freeze()


def _warm_up() -> None:
    """Import what searches import lazily, so that no run's time includes an import."""
    import pysat.examples.rc2  # noqa: F401


def _write_foils(out: Path, ref: ProblemRef, batch: FoilBatch) -> tuple[str, ...]:
    folder = out / "foils" / ref.domain / ref.problem
    folder.mkdir(parents=True, exist_ok=True)
    names = []
    for i, text in enumerate(batch.texts, start=1):
        name = f"foils/{ref.domain}/{ref.problem}/foil-{i}.plan"
        (out / name).write_text(text, encoding="utf-8")
        names.append(name)
    return tuple(names)


def _record(
    shared: _Inputs, size: int, method: str, heuristic: str, status: RunStatus, message: str
) -> RunRecord:
    ref = shared.ref
    return RunRecord(
        domain=ref.domain,
        problem=ref.problem,
        domain_file=str(ref.domain_file),
        problem_file=str(ref.problem_file),
        plan_file=shared.plan_file,
        plan_source=shared.plan_source,
        predicate_seed=shared.predicate_seed,
        predicates=shared.predicates,
        predicates_cost=shared.predicates_cost,
        foil_seed=shared.foil_seed,
        foil_count=size,
        foils=shared.foil_files[:size],
        method=method,
        heuristic=heuristic,
        status=status,
        cost=None,
        size=None,
        explanation=(),
        checks=0,
        seconds=Phases(loading=shared.loading, foils=shared.foils_seconds),
        message=message,
    )


_STATUS = {
    SearchStatus.OPTIMAL: RunStatus.OPTIMAL,
    SearchStatus.FEASIBLE: RunStatus.FEASIBLE,
    SearchStatus.UNDECIDED: RunStatus.UNDECIDED,
}


def _run_method(
    shared: _Inputs,
    compiled: CompiledTask,
    semantics: Semantics,
    plans: Sequence[tuple[GroundAction, ...]],
    method: str,
    heuristic: str,
    config: BenchConfig,
) -> RunRecord:
    base = _record(shared, len(plans), method, heuristic, RunStatus.UNDECIDED, "")
    lattice = complete_lattice(compiled, shared.predicates)
    checker = AbstractChecker(compiled, semantics)
    foils = tuple(
        Foil(name, actions) for name, actions in zip(shared.foil_files, plans, strict=False)
    )
    started = perf_counter()
    abstraction = minimal_abstraction_set(lattice, checker, foils)
    mmin = perf_counter() - started
    considered = tuple(f for f in foils if f.name in abstraction.considered)
    phases = replace(base.seconds, mmin=mmin)
    if len(considered) < len(foils) or not abstraction.minimal:
        dropped = [r for r in abstraction.foils if r.status is not FoilStatus.CONSIDERED]
        why = "; ".join(f"{r.foil}: {r.status.value}" for r in dropped) or abstraction.note
        return replace(base, seconds=phases, message=f"foils not all explainable: {why}")
    index = {p: i for i, p in enumerate(compiled.predicates)}
    costs = updates_costs(compiled.task, shared.predicates)
    started = perf_counter()
    problem = ExplanationProblem(
        checker,
        considered,
        tuple(abstraction.minimal),
        {index[p]: c for p, c in costs.items()},
        config.timeout or None,  # 0: no limit
    )
    result = METHODS[method](problem, 1, heuristic)
    search = perf_counter() - started
    status = _STATUS[result.status]
    if status is not RunStatus.OPTIMAL and (
        problem.stop_requested or (config.timeout > 0 and problem.elapsed() > config.timeout)
    ):
        status = RunStatus.TIMEOUT
    best = result.explanations[0] if result.explanations else None
    return replace(
        base,
        status=status,
        cost=best.cost if best is not None else None,
        size=best.size if best is not None else None,
        explanation=best.predicates if best is not None else (),
        checks=result.checks,
        seconds=replace(phases, search=search),
        message=result.message,
    )


def run_suite(
    config: BenchConfig,
    refs: Sequence[ProblemRef],
    spec: ExecutorSpec,
    done: Callable[[ProblemRef], None] | None = None,
) -> list[RunRecord]:
    """Every problem's records, in the suite's order wherever and however parallel they ran.

    A problem whose worker raised or died gets ``error`` records carrying the reason: reported,
    never dropped, and the other problems carry on.
    """
    work = [ProblemJob(ref, config) for ref in refs]
    results: dict[int, tuple[RunRecord, ...]] = {}
    with open_executor(spec) as executor:
        executor.check_files([str(r.problem_file) for r in refs])
        for outcome in executor.map_completed(run_problem, work):
            if outcome.done and outcome.value is not None:
                results[outcome.index] = outcome.value
            else:
                results[outcome.index] = _failed(work[outcome.index], outcome.reason)
            if done is not None:
                done(refs[outcome.index])
    return [record for i in range(len(work)) for record in results[i]]


def _failed(job: ProblemJob, reason: str) -> tuple[RunRecord, ...]:
    shared = _Inputs(job.ref, "", "", 0, (), 0.0, 0, (), 0.0, 0.0)
    return tuple(
        _record(shared, size, method, heuristic, RunStatus.ERROR, reason)
        for size in job.config.foil_sizes
        for method, heuristic in job.config.methods
    )
