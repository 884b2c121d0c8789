"""Whole-process time of `helm-cli` commands, side by side with a bare ``python -c pass``.

What users of the shell, batch scripts and CI feel is the time of the whole process, start-up
included, so each command is run as a real subprocess (the ``helm-cli`` script of this
environment) and compared with the interpreter alone; the ratios are printed after the table
(goals of issue 9: ``--version`` within 5x, ``validate`` of the rovers p01 plan within 8x, the
README's rovers p01 ``explain`` within 12x).

The caches are warm, as on any run after the first: one private cache folder
(``HELM_CLI_CACHE_DIR``) for the session, filled by the warm-up rounds. ``validate, no task
cache`` shows a run that loads (parses and checks) the task, with only the grammar cached.
Run with ``make bench``; the IPC cases skip when the benchmarks are absent.
"""

from __future__ import annotations

import os
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from benchmarks.conftest import Ratios

REPO = Path(__file__).resolve().parent.parent
PLANS = REPO / "tests" / "data" / "plans"
SEVEN = "have_soil_analysis,have_rock_analysis,calibrated,have_image,at_soil_sample,full,empty"
ROUNDS = 20
BASELINE = "python -c pass"


def benchmarks_root() -> Path:
    return Path(os.environ.get("HELM_BENCHMARKS", REPO.parent / "shared" / "benchmarks" / "ipc"))


def helm_command() -> list[str]:
    script = Path(sys.executable).parent / "helm-cli"
    return [str(script)] if script.is_file() else [sys.executable, "-m", "helm_cli"]


@pytest.fixture(scope="module")
def environment(tmp_path_factory: pytest.TempPathFactory) -> Iterator[dict[str, str]]:
    env = dict(os.environ)
    env["HELM_CLI_CACHE_DIR"] = str(tmp_path_factory.mktemp("helm-cli-cache"))
    env.pop("HELM_CLI_TASK_CACHE", None)
    yield env


def _time(benchmark: Any, argv: list[str], env: dict[str, str], codes: tuple[int, ...]) -> None:
    def run() -> int:
        return subprocess.run(
            argv, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=False
        ).returncode

    assert run() in codes  # also fills the caches before the timed rounds
    code = benchmark.pedantic(run, rounds=ROUNDS, iterations=1, warmup_rounds=2)
    assert code in codes


@pytest.fixture(scope="module")
def rovers_p01(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path, Path, Path]:
    root = benchmarks_root()
    domain, problem = root / "rovers" / "domain.pddl", root / "rovers" / "p01.pddl"
    if not problem.is_file():
        pytest.skip(f"IPC benchmarks not found at {root} (set HELM_BENCHMARKS)")
    plan = PLANS / "rovers" / "p01.plan"
    # the README's foil: the robot's plan without its sample_soil step
    steps = [s for s in plan.read_text().splitlines() if s.startswith("(")]
    foil = tmp_path_factory.mktemp("foil") / "no-soil.plan"
    foil.write_text("\n".join(s for s in steps if "sample_soil" not in s) + "\n")
    return domain, problem, plan, foil


@pytest.mark.benchmark(group="start-up (whole process)")
def test_python_pass(benchmark: Any, environment: dict[str, str], ratios: Ratios) -> None:
    _time(benchmark, [sys.executable, "-c", "pass"], environment, (0,))
    ratios.record(BASELINE, benchmark)


@pytest.mark.benchmark(group="start-up (whole process)")
def test_version(benchmark: Any, environment: dict[str, str], ratios: Ratios) -> None:
    _time(benchmark, [*helm_command(), "--version"], environment, (0,))
    ratios.record("helm-cli --version", benchmark)
    ratios.compare("start-up: --version (goal 5x)", "helm-cli --version", BASELINE)


@pytest.mark.benchmark(group="start-up (whole process)")
def test_help(benchmark: Any, environment: dict[str, str], ratios: Ratios) -> None:
    _time(benchmark, [*helm_command(), "--help"], environment, (0,))
    ratios.record("helm-cli --help", benchmark)
    ratios.compare("start-up: --help", "helm-cli --help", BASELINE)


@pytest.mark.benchmark(group="start-up (whole process)")
def test_validate_rovers_p01(
    benchmark: Any,
    environment: dict[str, str],
    rovers_p01: tuple[Path, Path, Path, Path],
    ratios: Ratios,
) -> None:
    domain, problem, plan, _ = rovers_p01
    argv = [*helm_command(), "validate", str(domain), str(problem), str(plan)]
    _time(benchmark, argv, environment, (0,))
    ratios.record("helm-cli validate p01", benchmark)
    ratios.compare("start-up: validate rovers p01 (goal 8x)", "helm-cli validate p01", BASELINE)


@pytest.mark.benchmark(group="start-up (whole process)")
def test_validate_rovers_p01_no_task_cache(
    benchmark: Any,
    environment: dict[str, str],
    rovers_p01: tuple[Path, Path, Path, Path],
    ratios: Ratios,
) -> None:
    domain, problem, plan, _ = rovers_p01
    argv = [*helm_command(), "validate", str(domain), str(problem), str(plan)]
    _time(benchmark, argv, {**environment, "HELM_CLI_TASK_CACHE": "0"}, (0,))
    ratios.record("helm-cli validate p01, no task cache", benchmark)
    ratios.compare(
        "start-up: validate rovers p01, task loaded (grammar cache only)",
        "helm-cli validate p01, no task cache",
        BASELINE,
    )


@pytest.mark.benchmark(group="start-up (whole process)")
def test_explain_rovers_p01(
    benchmark: Any,
    environment: dict[str, str],
    rovers_p01: tuple[Path, Path, Path, Path],
    ratios: Ratios,
) -> None:
    domain, problem, _, foil = rovers_p01
    argv = [*helm_command(), "explain", str(domain), str(problem), str(foil), "--abstract", SEVEN]
    _time(benchmark, argv, environment, (0,))
    ratios.record("helm-cli explain p01", benchmark)
    ratios.compare("start-up: explain rovers p01 (goal 12x)", "helm-cli explain p01", BASELINE)
