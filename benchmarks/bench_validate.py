"""Validations per second of the 28-step rovers p08 plan: helm-cli against unified-planning.

Two groups, each side by side with the matching unified-planning measurement:

``checked plan``
    the plan is already parsed and compiled (helm-cli) or parsed into a ``SequentialPlan`` (UP):
    (a) helm-cli ``is_valid``, (b) helm-cli ``validate`` (the full report), and
    (d) UP's ``sequential_plan_validator``.
``plan text``
    from the plan's text: (c) helm-cli ``parse_plan_text`` + ``compile_plan`` + ``validate`` with a
    warm :class:`CompiledTask` (its ground actions are cached), and UP's ``parse_plan_string`` +
    ``sequential_plan_validator``.

The ratios UP/helm-cli for (a) and (c) are printed after the table (see ``conftest.py``).
Run with ``make bench``; skipped when the IPC benchmarks are absent.
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest

from benchmarks.conftest import Ratios
from helm_cli.compiling.compiled import CompiledTask, GroundAction, compile_plan
from helm_cli.loading.load import load_task
from helm_cli.loading.plans import parse_plan_text
from helm_cli.semantics.validation import Semantics, is_valid, validate

REPO = Path(__file__).resolve().parent.parent
PLAN = REPO / "tests" / "data" / "plans" / "rovers" / "p08.plan"


def benchmarks_root() -> Path:
    return Path(os.environ.get("HELM_BENCHMARKS", REPO.parent / "shared" / "benchmarks" / "ipc"))


@dataclass(frozen=True)
class Setup:
    compiled: CompiledTask
    actions: tuple[GroundAction, ...]
    text: str
    up_problem: Any
    up_plan: Any
    up_reader: Any
    up_validator: Any


@pytest.fixture(scope="module")
def setup(ratios: Ratios) -> Iterator[Setup]:
    root = benchmarks_root()
    domain, problem = root / "rovers" / "domain.pddl", root / "rovers" / "p08.pddl"
    if not problem.is_file():
        pytest.skip(f"IPC benchmarks not found at {root} (set HELM_BENCHMARKS)")
    from unified_planning.engines import ValidationResultStatus
    from unified_planning.io import PDDLReader
    from unified_planning.shortcuts import PlanValidator, get_environment

    get_environment().credits_stream = None
    text = PLAN.read_text(encoding="utf-8")
    compiled = CompiledTask(load_task(domain, problem))
    actions = compile_plan(compiled, parse_plan_text(text, PLAN.name))
    reader = PDDLReader()
    up_problem = reader.parse_problem(str(domain), str(problem))
    up_plan = reader.parse_plan_string(up_problem, text)
    ratios.compare("(a) checked plan", "up validate", "helm is_valid")
    ratios.compare("(c) from plan text", "up parse+validate", "helm parse+compile+validate")
    with PlanValidator(name="sequential_plan_validator") as validator:
        assert is_valid(compiled, actions, Semantics.STRICT)
        status = validator.validate(up_problem, up_plan).status
        assert status == ValidationResultStatus.VALID
        yield Setup(compiled, actions, text, up_problem, up_plan, reader, validator)


@pytest.mark.benchmark(group="rovers p08 (28 steps): checked plan")
def test_helm_is_valid(benchmark: Any, setup: Setup, ratios: Ratios) -> None:
    assert benchmark(is_valid, setup.compiled, setup.actions, Semantics.STRICT)
    ratios.record("helm is_valid", benchmark)


@pytest.mark.benchmark(group="rovers p08 (28 steps): checked plan")
def test_helm_validate(benchmark: Any, setup: Setup, ratios: Ratios) -> None:
    assert benchmark(validate, setup.compiled, setup.actions, Semantics.STRICT).valid
    ratios.record("helm validate", benchmark)


@pytest.mark.benchmark(group="rovers p08 (28 steps): checked plan")
def test_up_validate(benchmark: Any, setup: Setup, ratios: Ratios) -> None:
    result = benchmark(setup.up_validator.validate, setup.up_problem, setup.up_plan)
    assert result.status.name == "VALID"
    ratios.record("up validate", benchmark)


@pytest.mark.benchmark(group="rovers p08 (28 steps): from plan text")
def test_helm_parse_compile_validate(benchmark: Any, setup: Setup, ratios: Ratios) -> None:
    compiled = setup.compiled

    def run() -> bool:
        actions = compile_plan(compiled, parse_plan_text(setup.text, PLAN.name))
        return validate(compiled, actions, Semantics.STRICT).valid

    assert benchmark(run)
    ratios.record("helm parse+compile+validate", benchmark)


@pytest.mark.benchmark(group="rovers p08 (28 steps): from plan text")
def test_up_parse_validate(benchmark: Any, setup: Setup, ratios: Ratios) -> None:
    def run() -> bool:
        plan = setup.up_reader.parse_plan_string(setup.up_problem, setup.text)
        return bool(setup.up_validator.validate(setup.up_problem, plan).status.name == "VALID")

    assert benchmark(run)
    ratios.record("up parse+validate", benchmark)
