"""The executor layer: local processes and a real Dask cluster give the same results, in order.

The Dask tests start a ``LocalCluster`` with worker processes on the loopback address (a few
seconds, once per module) and connect to it as to any remote scheduler (``tcp://...``). Faults
are real: tasks that kill their own worker process with ``os._exit`` (on their first attempt
only, through a marker file, or on every attempt), tasks that raise, bad manifest lines, and a
worker killed from outside while a batch runs.
"""

from __future__ import annotations

import json
import logging
import os
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import pytest
from click.testing import CliRunner
from conftest import default_sigint
from hypothesis import given
from hypothesis import strategies as st

from helm_cli.cli.batch import run_request
from helm_cli.cli.main import cli
from helm_cli.executors import (
    ExecutorError,
    ExecutorSpec,
    LocalExecutor,
    Outcome,
    OutcomeStatus,
    Reorder,
    in_order,
    open_executor,
)
from helm_cli.explain.manifest import read_manifest
from helm_cli.explain.request import ExplainRequest

REPO = Path(__file__).resolve().parent.parent
REGRESSION = REPO / "tests" / "data" / "regression"
MANIFEST = REGRESSION / "manifest.jsonl"
RETRIES = 1  # the cluster fixture's allowed-failures: a task runs at most twice


# tasks (module level: worker processes import them by name) -----------------------------------


def square(job: tuple[int, str, str]) -> int:
    """``job`` = (x, mode, folder); mode says how the task misbehaves."""
    x, mode, folder = job
    marker = Path(folder) / f"attempted-{x}"
    first = not marker.exists()
    marker.touch()
    if mode == "die-always" or (mode == "die-once" and first):
        os._exit(1)
    if mode == "raise":
        raise ValueError(f"task {x} refuses")
    if mode == "slow":
        time.sleep(0.3)
    return x * x


def flaky_request(job: tuple[ExplainRequest, str]) -> dict[str, Any]:
    """A real explain task whose worker dies the first time it is tried."""
    request, marker = job
    if not os.path.exists(marker):
        Path(marker).touch()
        os._exit(1)
    return run_request(request)


# helpers ------------------------------------------------------------------------------------


def _stable(value: Any) -> Any:
    """A result without its measured time, the one field that may differ between runs."""
    if isinstance(value, dict):
        return {k: _stable(v) for k, v in value.items() if k != "seconds"}
    if isinstance(value, list):
        return [_stable(v) for v in value]
    return value


def _batch(*args: str) -> tuple[int, list[dict[str, Any]], str]:
    result = CliRunner().invoke(cli, ["batch", *args])
    if result.exception is not None and not isinstance(result.exception, SystemExit):
        raise result.exception
    return result.exit_code, [json.loads(x) for x in result.stdout.splitlines()], result.stderr


@pytest.fixture
def benchmarks(ipc: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """The committed manifests name the IPC files as $HELM_BENCHMARKS/...; make it absolute."""
    root = ipc.resolve()
    monkeypatch.setenv("HELM_BENCHMARKS", str(root))
    return root


def regression_lines() -> list[str]:
    """The 30 regression lines, with the paths relative to their folder made absolute."""
    text = MANIFEST.read_text(encoding="utf-8")
    text = text.replace('"foils/', f'"{REGRESSION}/foils/')
    return text.replace('"../plans/', f'"{REGRESSION.parent}/plans/').splitlines()


@pytest.fixture
def mixed_manifest(benchmarks: Path, tmp_path: Path) -> Path:
    """The 30 regression lines with three bad ones and a comment among them."""
    lines = regression_lines()
    good = json.loads(lines[6])
    bad = [
        "not JSON at all",
        json.dumps({**good, "foils": ["foils/no-such-foil.plan"]}),
        json.dumps({**good, "method": "magic"}),
    ]
    body = [*lines[:5], bad[0], "# a comment", *lines[5:17], bad[1], *lines[17:], bad[2]]
    path = tmp_path / "mixed.jsonl"
    path.write_text("\n".join(body) + "\n", encoding="utf-8")
    return path


@contextmanager
def local_cluster(allowed_failures: int = RETRIES) -> Iterator[Any]:
    """A real Dask cluster: scheduler in this process, two worker processes, all on 127.0.0.1."""
    dask = pytest.importorskip("dask")
    distributed = pytest.importorskip("distributed")
    settings = {
        "distributed.scheduler.allowed-failures": allowed_failures,
        "distributed.scheduler.worker-saturation": 1.0,
    }
    with dask.config.set(settings):
        local = distributed.LocalCluster(
            n_workers=2,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address=":0",  # any free port (its HTTP server always starts)
            silence_logs=logging.WARNING,  # shown by pytest when a test fails
        )
    try:
        yield local
    finally:
        local.close()


@pytest.fixture(scope="module")
def cluster() -> Iterator[Any]:
    """One cluster for the tests that do not kill workers."""
    with local_cluster() as local:
        yield local


@pytest.fixture
def fresh_cluster() -> Iterator[Any]:
    """A cluster of its own for a test that kills workers (Dask restarts them, but a test must
    not depend on how fast, nor on the previous test's restarts)."""
    with local_cluster() as local:
        yield local


# ordering -----------------------------------------------------------------------------------


@given(st.permutations(list(range(12))))
def test_in_order_yields_every_outcome_in_input_order(order: list[int]) -> None:
    outcomes = [Outcome(i, OutcomeStatus.DONE, i) for i in order]
    assert [o.index for o in in_order(outcomes)] == list(range(12))


@given(st.permutations(list(range(10))), st.integers(0, 10))
def test_reorder_holds_exactly_the_finished_lines_after_a_gap(order: list[int], cut: int) -> None:
    reorder: Reorder[int] = Reorder()
    released = [o.index for i in order[:cut] for o in reorder.push(Outcome(i, OutcomeStatus.DONE))]
    held = [o.index for o in reorder.held()]
    finished = set(order[:cut])
    prefix = next((i for i in range(10) if i not in finished), 10)
    assert released == list(range(prefix))
    assert held == sorted(finished - set(range(prefix)))


# local executor -----------------------------------------------------------------------------


@pytest.mark.parametrize("jobs", [1, 2])
def test_local_results_in_input_order_and_a_raising_task_is_reported(
    tmp_path: Path, jobs: int
) -> None:
    modes = ["slow", "ok", "raise", "ok", "ok", "slow", "ok"]
    jobs_ = [(x, mode, str(tmp_path)) for x, mode in enumerate(modes)]
    with LocalExecutor(jobs, retries=2) as executor:
        outcomes = list(executor.map_ordered(square, jobs_))
    assert [o.index for o in outcomes] == list(range(len(modes)))
    assert [o.value for o in outcomes] == [
        x * x if m != "raise" else None for x, m in enumerate(modes)
    ]
    failed = outcomes[2]
    assert failed.status is OutcomeStatus.FAILED
    assert failed.reason == "ValueError: task 2 refuses (3 attempts)"


def test_local_pool_survives_workers_that_die(tmp_path: Path) -> None:
    """A death breaks Python's whole pool; only the guilty task may run out of retries."""
    modes = ["ok", "die-once", "ok", "slow", "die-always", "ok", "ok", "ok", "slow"]
    jobs_ = [(x, mode, str(tmp_path)) for x, mode in enumerate(modes)]
    with LocalExecutor(2, retries=1) as executor:
        outcomes = list(executor.map_ordered(square, jobs_))
    assert [o.index for o in outcomes] == list(range(len(modes)))
    for x, (mode, outcome) in enumerate(zip(modes, outcomes, strict=True)):
        if mode == "die-always":
            assert outcome.status is OutcomeStatus.LOST
            assert outcome.reason == "its worker process died (2 attempts)"
        else:
            assert outcome.status is OutcomeStatus.DONE, (x, outcome)
            assert outcome.value == x * x


# Dask ---------------------------------------------------------------------------------------


def test_dask_executor_matches_the_local_one_with_faults(
    fresh_cluster: Any, tmp_path: Path
) -> None:
    modes = ["ok", "die-once", "raise", "ok", "die-always", "ok", "slow", "ok"]
    local_dir, dask_dir = tmp_path / "local", tmp_path / "dask"
    local_dir.mkdir()
    dask_dir.mkdir()
    with LocalExecutor(2, retries=RETRIES) as executor:
        local = list(
            executor.map_ordered(square, [(x, m, str(local_dir)) for x, m in enumerate(modes)])
        )
    spec = ExecutorSpec(scheduler=fresh_cluster.scheduler_address, retries=RETRIES)
    with open_executor(spec) as executor:
        remote = list(
            executor.map_ordered(square, [(x, m, str(dask_dir)) for x, m in enumerate(modes)])
        )
    assert [(o.index, o.status, o.value) for o in remote] == [
        (o.index, o.status, o.value) for o in local
    ]
    assert remote[4].status is OutcomeStatus.LOST
    assert "2 attempts" in remote[4].reason
    assert remote[2].reason == "ValueError: task 2 refuses (2 attempts)"
    # a die-once task really died once: it ran twice
    assert (dask_dir / "attempted-1").exists() and remote[1].value == 1


def test_dask_batch_equals_the_local_batch_on_ipc_lines(cluster: Any, mixed_manifest: Path) -> None:
    code1, serial, _ = _batch(str(mixed_manifest), "--jobs", "1")
    code2, pooled, _ = _batch(str(mixed_manifest), "--jobs", "2")
    code3, dask, _ = _batch(str(mixed_manifest), "--scheduler", cluster.scheduler_address)
    assert len(serial) == 33
    assert code1 == code2 == code3 == 1  # the bad lines
    assert _stable(pooled) == _stable(serial)
    assert _stable(dask) == _stable(serial)
    # results come in manifest order; the bad lines are reported, the others explained
    numbers = [r["line"] for r in dask]
    assert numbers == sorted(numbers)
    bad = [r for r in dask if not r["ok"]]
    assert [r["line"] for r in bad] == [6, 20, 34]
    assert "not JSON" in bad[0]["error"]["message"]
    assert "no such file" in bad[1]["error"]["message"]
    assert "unknown method" in bad[2]["error"]["message"]
    assert all(r["exit_code"] == 0 for r in dask if r["ok"])


def test_a_worker_killed_mid_batch_loses_no_line(benchmarks: Path, tmp_path: Path) -> None:
    lines = read_manifest(str(MANIFEST))
    requests = [line.request for line in lines if line.request is not None]
    assert len(requests) == 30
    with LocalExecutor(1) as executor:
        reference = [o.value for o in executor.map_ordered(run_request, requests)]
    killers = {3, 17}  # these kill their worker on their first attempt
    jobs = [
        (r, str(tmp_path / f"killed-{i}") if i in killers else os.devnull)
        for i, r in enumerate(requests)
    ]
    # two deaths allowed per line: Dask may also charge a line that was being handed to a worker
    # at the moment another line killed it
    with local_cluster(allowed_failures=2) as cluster:
        spec = ExecutorSpec(scheduler=cluster.scheduler_address, retries=2)
        with open_executor(spec) as executor:
            outcomes = list(executor.map_ordered(flaky_request, jobs))
    assert [o.status for o in outcomes] == [OutcomeStatus.DONE] * 30
    assert _stable([o.value for o in outcomes]) == _stable(reference)
    assert all((tmp_path / f"killed-{i}").exists() for i in killers)


def test_a_worker_killed_from_outside_loses_no_line(fresh_cluster: Any, tmp_path: Path) -> None:
    distributed = pytest.importorskip("distributed")
    address = fresh_cluster.scheduler_address
    client = distributed.Client(address, set_as_default=False)
    try:
        spec = ExecutorSpec(scheduler=address, retries=RETRIES)
        jobs = [(x, "slow", str(tmp_path)) for x in range(12)]
        with open_executor(spec) as executor:
            values = []
            for outcome in executor.map_ordered(square, jobs):
                if outcome.index == 1:  # both workers are busy with slow tasks now
                    victim = sorted(client.scheduler_info()["workers"])[0]
                    pid = client.run(os.getpid, workers=[victim])[victim]
                    os.kill(pid, signal.SIGKILL)  # as the out-of-memory killer would
                values.append(outcome.value)
        assert values == [x * x for x in range(12)]
    finally:
        client.close()


def test_unreachable_scheduler_is_a_clear_error(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr("helm_cli.executors.cluster.CONNECT_TIMEOUT", "1s")
    code, results, stderr = _batch(str(MANIFEST), "--scheduler", "tcp://127.0.0.1:9")
    assert code == 2 and results == []
    assert "cannot reach a Dask scheduler at 'tcp://127.0.0.1:9'" in stderr
    assert "Traceback" not in stderr


@pytest.mark.parametrize("address", ["local:0", "local:two"])
def test_bad_local_address_is_a_clear_error(address: str) -> None:
    code, _, stderr = _batch(str(MANIFEST), "--scheduler", address)
    assert code == 2
    assert f"bad scheduler address '{address}'" in stderr


def test_jobs_and_scheduler_exclude_each_other() -> None:
    code, _, stderr = _batch(str(MANIFEST), "--jobs", "2", "--scheduler", "local:2")
    assert code == 2 and "exclude each other" in stderr


# interrupts ---------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("signum", "options"),
    [
        pytest.param(signal.SIGINT, ("--jobs", "1"), id="sigint-serial"),
        pytest.param(signal.SIGINT, ("--jobs", "2"), id="sigint-pool"),
        pytest.param(signal.SIGTERM, (), id="sigterm"),
        pytest.param(
            signal.SIGINT, ("--scheduler", "local:2"), id="sigint-dask", marks=pytest.mark.slow
        ),
    ],
)
def test_interrupt_keeps_finished_lines_in_order_and_exits_3(
    benchmarks: Path, tmp_path: Path, signum: int, options: tuple[str, ...]
) -> None:
    lines = regression_lines() * 8  # 240 lines, several seconds
    manifest, out = tmp_path / "long.jsonl", tmp_path / "out.jsonl"
    manifest.write_text("\n".join(lines) + "\n", encoding="utf-8")
    command = [sys.executable, "-m", "helm_cli", "batch", str(manifest), "-o", str(out)]
    process = subprocess.Popen(
        [*command, *options], stderr=subprocess.PIPE, text=True, preexec_fn=default_sigint
    )
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and _count(out) < 5:
        time.sleep(0.05)
    process.send_signal(signum)
    _, stderr = process.communicate(timeout=60)
    assert process.returncode == 3, stderr
    assert "interrupted: kept the" in stderr and "Traceback" not in stderr
    kept = [json.loads(x) for x in out.read_text(encoding="utf-8").splitlines()]
    assert 5 <= len(kept) < len(lines)
    numbers = [r["line"] for r in kept]
    assert numbers == sorted(set(numbers))
    expected = [json.loads(x) for x in (REGRESSION / "expected.jsonl").read_text().splitlines()]
    for result in kept:  # every kept line is a whole, correct result
        want = expected[(result["line"] - 1) % 30]
        assert result["ok"] and result["exit_code"] == want["exit_code"]
        assert [e["cost"] for e in result["result"]["explanations"]] == [
            e["cost"] for e in want["explanations"]
        ]


def _count(path: Path) -> int:
    return len(path.read_text(encoding="utf-8").splitlines()) if path.exists() else 0


def test_workers_that_cannot_see_a_file_stop_the_batch_early(cluster: Any) -> None:
    spec = ExecutorSpec(scheduler=cluster.scheduler_address)
    with open_executor(spec) as executor:
        executor.check_files([str(MANIFEST)])  # every worker sees this one
        with pytest.raises(
            ExecutorError, match=r"cannot read /nowhere/a\.pddl and 1 more"
        ) as error:
            executor.check_files([str(MANIFEST), "/nowhere/a.pddl", "/nowhere/b.pddl"])
    assert error.value.hint is not None and "same absolute paths" in error.value.hint
