"""Batch throughput: 2 local worker processes against 2 Dask workers, on this machine.

The work is a 200-line manifest: the 30 lines of the CI regression set
(``tests/data/regression``, five IPC domains) repeated. Each run is what ``batch`` does with
its executor: ``--jobs 2`` starts its process pool for the batch (included in the time), while
the Dask workers are a cluster already running (a ``LocalCluster`` with two worker processes on
127.0.0.1, started once, as ``dask scheduler`` / ``dask worker`` would be). 200 and 1000
tasks with a trivial function give each executor's cost per task and its start-up. Throughputs
(lines per second) and the overhead per task are printed after the table; the README quotes them.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import Any

import pytest

from helm_cli.cli.batch import run_request
from helm_cli.executors import ExecutorSpec, LocalExecutor, open_executor
from helm_cli.explain.manifest import read_manifest
from helm_cli.explain.request import ExplainRequest
from helm_cli.render import number
from tests.conftest import REPO, require_benchmarks

LINES = 200
MANIFEST = REPO / "tests" / "data" / "regression" / "manifest.jsonl"


@pytest.fixture(scope="module")
def requests() -> list[ExplainRequest]:
    root = require_benchmarks()
    lines = read_manifest(str(MANIFEST), {"HELM_BENCHMARKS": str(Path(root).resolve())})
    base = [line.request for line in lines if line.request is not None]
    return [base[i % len(base)] for i in range(LINES)]


@pytest.fixture(scope="module")
def scheduler() -> Iterator[str]:
    dask = pytest.importorskip("dask")
    distributed = pytest.importorskip("distributed")
    with dask.config.set({"distributed.scheduler.worker-saturation": 1.0}):
        cluster = distributed.LocalCluster(
            n_workers=2,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address=":0",
            silence_logs=logging.CRITICAL,
        )
    try:
        yield cluster.scheduler_address
    finally:
        cluster.close()


def _drain(spec: ExecutorSpec, fn: Callable[[Any], Any], items: Sequence[Any]) -> int:
    with open_executor(spec) as executor:
        outcomes = list(executor.map_ordered(fn, items))
    assert all(o.done for o in outcomes)
    return len(outcomes)


def _report(ratios: Any, name: str, benchmark: Any, tasks: int) -> None:
    ratios.record(name, benchmark)
    stats = getattr(benchmark, "stats", None)
    if stats is not None:
        median = stats.stats.median
        ratios.note(
            f"{name}: {tasks} tasks in {median:.2f} s (median): {tasks / median:,.1f} tasks/s, "
            f"{median / tasks * 1e3:.2f} ms per task"
        )


@pytest.mark.parametrize("executor", ["local-2", "dask-2"])
def test_batch_200_ipc_lines(
    benchmark: Any, ratios: Any, requests: list[ExplainRequest], scheduler: str, executor: str
) -> None:
    spec = ExecutorSpec(jobs=2) if executor == "local-2" else ExecutorSpec(scheduler=scheduler)
    benchmark.group = f"batch: {LINES} IPC lines (regression set repeated), 2 workers"
    done = benchmark.pedantic(
        _drain, args=(spec, run_request, requests), rounds=3, iterations=1, warmup_rounds=1
    )
    assert done == LINES
    _report(ratios, f"{executor} lines", benchmark, LINES)
    ratios.compare("200 IPC lines", "dask-2 lines", "local-2 lines")


TRIVIAL = (200, 1000)


@pytest.mark.parametrize(
    ("executor", "tasks"), [(e, n) for e in ("local-2", "dask-2") for n in TRIVIAL]
)
def test_fixed_cost_per_task(
    benchmark: Any, ratios: Any, scheduler: str, executor: str, tasks: int
) -> None:
    """Tasks doing nothing: what the executor itself costs. The slope between the two sizes is
    the cost per task; what is left at zero tasks is the start-up (the local pool's processes)."""
    spec = ExecutorSpec(jobs=2) if executor == "local-2" else ExecutorSpec(scheduler=scheduler)
    benchmark.group = "executor overhead: trivial tasks, 2 workers"
    done = benchmark.pedantic(
        _drain, args=(spec, number, list(range(tasks))), rounds=3, iterations=1, warmup_rounds=1
    )
    assert done == tasks
    name = f"{executor} {tasks} trivial"
    ratios.record(name, benchmark)
    small, large = (f"{executor} {n} trivial" for n in TRIVIAL)
    if tasks == TRIVIAL[-1] and small in ratios.medians and large in ratios.medians:
        a, b = ratios.medians[small], ratios.medians[large]
        slope = (b - a) / (TRIVIAL[1] - TRIVIAL[0])
        ratios.note(
            f"{executor}: {slope * 1e3:.2f} ms per task, {a - slope * TRIVIAL[0]:.2f} s fixed "
            f"(trivial tasks: {TRIVIAL[0]} in {a:.2f} s, {TRIVIAL[1]} in {b:.2f} s, medians)"
        )
    ratios.compare(f"{tasks} trivial tasks", f"dask-2 {tasks} trivial", f"local-2 {tasks} trivial")


def test_serial_reference(benchmark: Any, ratios: Any, requests: list[ExplainRequest]) -> None:
    """One process, no executor overhead: the work itself."""
    benchmark.group = f"batch: {LINES} IPC lines (regression set repeated), 2 workers"

    def serial() -> int:
        return len(list(LocalExecutor(1).map_ordered(run_request, requests)))

    assert benchmark.pedantic(serial, rounds=2, iterations=1) == LINES
    _report(ratios, "serial lines", benchmark, LINES)
