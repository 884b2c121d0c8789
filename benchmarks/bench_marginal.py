"""Marginal time per plan of ``helm-cli validate DOMAIN PROBLEM PLAN...``, against unified-planning.

The 48-step barman pfile01-001 plan, as 400 files: ``helm-cli validate`` with all 400 and with one
(the command's own code, in this process: loading the task, reading, checking, compiling and
validating each plan, printing the report); the marginal time per plan is the difference of the
medians over 399. unified-planning's side is, per plan, ``parse_plan_string`` plus
``SequentialPlanValidator.validate`` with the problem parsed once (its parsing is not counted).
Goal of issue 9: helm-cli's marginal time per plan at least 1000x below UP's.
"""

from __future__ import annotations

import contextlib
import io
import os
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest

from benchmarks.conftest import Ratios
from helm_cli.cli.validate import validate_command

REPO = Path(__file__).resolve().parent.parent
PLAN = REPO / "tests" / "data" / "plans" / "barman" / "pfile01-001.plan"
COPIES = 400


def benchmarks_root() -> Path:
    return Path(os.environ.get("HELM_BENCHMARKS", REPO.parent / "shared" / "benchmarks" / "ipc"))


@dataclass(frozen=True)
class Setup:
    domain: Path
    problem: Path
    plans: tuple[Path, ...]
    text: str
    up_problem: Any
    up_reader: Any
    up_validator: Any


@pytest.fixture(scope="module")
def setup(tmp_path_factory: pytest.TempPathFactory, ratios: Ratios) -> Iterator[Setup]:
    root = benchmarks_root()
    domain, problem = root / "barman" / "domain.pddl", root / "barman" / "pfile01-001.pddl"
    if not problem.is_file():
        pytest.skip(f"IPC benchmarks not found at {root} (set HELM_BENCHMARKS)")
    from unified_planning.io import PDDLReader
    from unified_planning.shortcuts import PlanValidator, get_environment

    get_environment().credits_stream = None
    text = PLAN.read_text(encoding="utf-8")
    folder = tmp_path_factory.mktemp("barman-plans")
    plans = tuple(folder / f"plan{i:03}.plan" for i in range(COPIES))
    for path in plans:
        path.write_text(text, encoding="utf-8")
    reader = PDDLReader()
    up_problem = reader.parse_problem(str(domain), str(problem))
    cache = pytest.MonkeyPatch()
    cache.setenv("HELM_CLI_CACHE_DIR", str(tmp_path_factory.mktemp("helm-cli-cache")))
    ratios.compare(
        "validate, marginal per 48-step barman plan (goal 1000x)",
        "up parse+validate per plan",
        "helm-cli validate marginal per plan",
    )
    with PlanValidator(name="sequential_plan_validator") as validator:
        yield Setup(domain, problem, plans, text, up_problem, reader, validator)
    cache.undo()


def _validate(setup: Setup, plans: tuple[Path, ...]) -> str:
    out = io.StringIO()
    args = [str(setup.domain), str(setup.problem), *map(str, plans)]
    with contextlib.redirect_stdout(out), contextlib.suppress(SystemExit):
        validate_command.main(args=args, prog_name="helm-cli validate", standalone_mode=False)
    return out.getvalue()


def _record_marginal(ratios: Ratios) -> None:
    many, one = ratios.medians.get("helm validate x400"), ratios.medians.get("helm validate x1")
    if many is not None and one is not None:
        ratios.medians["helm-cli validate marginal per plan"] = (many - one) / (COPIES - 1)


@pytest.mark.benchmark(group="barman pfile01-001 (48 steps): validate many plans")
def test_helm_validate_one(benchmark: Any, setup: Setup, ratios: Ratios) -> None:
    report = benchmark.pedantic(_validate, args=(setup, setup.plans[:1]), rounds=30, iterations=1)
    assert report.count("valid under noop semantics (48 steps, cost 102)") == 1
    ratios.record("helm validate x1", benchmark)
    _record_marginal(ratios)


@pytest.mark.benchmark(group="barman pfile01-001 (48 steps): validate many plans")
def test_helm_validate_400(benchmark: Any, setup: Setup, ratios: Ratios) -> None:
    report = benchmark.pedantic(_validate, args=(setup, setup.plans), rounds=30, iterations=1)
    assert report.count("valid under noop semantics (48 steps, cost 102)") == COPIES
    ratios.record("helm validate x400", benchmark)
    _record_marginal(ratios)


@pytest.mark.benchmark(group="barman pfile01-001 (48 steps): validate many plans")
def test_up_parse_validate_one(benchmark: Any, setup: Setup, ratios: Ratios) -> None:
    def run() -> str:
        plan = setup.up_reader.parse_plan_string(setup.up_problem, setup.text)
        return str(setup.up_validator.validate(setup.up_problem, plan).status.name)

    assert benchmark.pedantic(run, rounds=10, iterations=1, warmup_rounds=1) == "VALID"
    ratios.record("up parse+validate per plan", benchmark)
