"""`helm-cli plan`: Fast Downward through unified-planning, checked independently.

The plan written for p01 of each IPC domain is validated by unified-planning's
``SequentialPlanValidator`` (not only by helm-cli's own validator, which `plan` already runs), and
its cost line must equal UP's metric. The optimal configuration must never be worse than
lama-first. Tests that run Fast Downward skip when the planners extra is absent; the "extra
missing" tests simulate its absence and run everywhere.
"""

from __future__ import annotations

import importlib.util
import json
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
from click.testing import CliRunner, Result
from conftest import REPO, ipc_problem_path, require_benchmarks

from helm_cli.cli.main import cli
from helm_cli.compiling.compiled import CompiledTask, compile_plan
from helm_cli.loading.load import load_task
from helm_cli.loading.plans import read_plan
from helm_cli.semantics.validation import Semantics, validate

HAS_FD = importlib.util.find_spec("up_fast_downward") is not None
needs_fd = pytest.mark.skipif(not HAS_FD, reason="planners extra (up-fast-downward) not installed")
P01 = {
    "barman": "pfile01-001",
    "rovers": "p01",
    "satellite": "p01-pfile1",
    "sokoban": "p01",
    "woodworking": "p01",
}
DEMO = (str(REPO / "domains" / "rover-battery.pddl"), str(REPO / "problems" / "rover-battery.pddl"))
EXTRA_HINT = "pip install 'helm-cli[planners]'"


def run(*args: str) -> Result:
    return CliRunner().invoke(cli, [str(a) for a in args])


def plan_json(*args: str, code: int = 0) -> dict[str, Any]:
    result = run("plan", *args, "--json")
    assert result.exit_code == code, (result.exit_code, result.stdout, result.stderr)
    document: dict[str, Any] = json.loads(result.stdout)
    assert document["schema"] == "helm-cli/plan/1"
    return document


def up_validate(domain: Path, problem: Path, plan: Path) -> tuple[bool, float | None]:
    from unified_planning.engines import ValidationResultStatus
    from unified_planning.io import PDDLReader
    from unified_planning.shortcuts import PlanValidator

    reader = PDDLReader()
    up_problem = reader.parse_problem(str(domain), str(problem))
    up_plan = reader.parse_plan(up_problem, str(plan))
    with PlanValidator(name="sequential_plan_validator") as validator:
        result = validator.validate(up_problem, up_plan)
    metrics = result.metric_evaluations
    metric = float(next(iter(metrics.values()))) if metrics else None
    return result.status == ValidationResultStatus.VALID, metric


@needs_fd
@pytest.mark.parametrize("domain", sorted(P01))
def test_plan_validates_with_unified_planning(domain: str, tmp_path: Path) -> None:
    domain_file, problem_file = ipc_problem_path(require_benchmarks(), domain, P01[domain])
    out = tmp_path / "robot.plan"
    document = plan_json(str(domain_file), str(problem_file), "-o", str(out))
    assert document["status"] == "solved"
    assert document["configuration"] == "lama-first"
    assert document["validated"] is True
    text = out.read_text(encoding="utf-8")
    steps = [line for line in text.splitlines() if line.startswith("(")]
    assert steps == document["plan"]
    assert all(step == step.lower() for step in steps)
    assert text.splitlines()[-1].startswith("; cost = ")
    up_valid, up_metric = up_validate(domain_file, problem_file, out)
    assert up_valid, "unified-planning rejects the written plan"
    task = load_task(domain_file, problem_file)
    plan = read_plan(out)
    ours = validate(CompiledTask(task), compile_plan(CompiledTask(task), plan), Semantics.STRICT)
    assert ours.valid
    assert plan.declared_cost == ours.cost == document["cost"]
    if task.domain.uses_action_costs:
        assert up_metric == document["cost"]
        assert "(general cost)" in text
    else:
        assert document["cost"] == len(steps)
        assert "(unit cost)" in text


@needs_fd
@pytest.mark.parametrize("domain", ["sokoban", "woodworking", "rovers"])
def test_optimal_is_never_worse_than_lama(domain: str) -> None:
    domain_file, problem_file = ipc_problem_path(require_benchmarks(), domain, P01[domain])
    lama = plan_json(str(domain_file), str(problem_file))
    optimal = plan_json(str(domain_file), str(problem_file), "--optimal")
    assert optimal["status"] == "solved-optimally" and optimal["optimal"] is True
    assert optimal["planner"] == "fast-downward-opt"
    assert lama["optimal"] is False
    assert optimal["cost"] <= lama["cost"]


@needs_fd
def test_stdout_plan_reads_back(tmp_path: Path) -> None:
    result = run("plan", *DEMO)
    assert result.exit_code == 0, result.stderr
    path = tmp_path / "p.plan"
    path.write_text(result.stdout, encoding="utf-8")
    compiled = CompiledTask(load_task(*DEMO))
    plan = read_plan(path)
    assert validate(compiled, compile_plan(compiled, plan), Semantics.STRICT).valid
    assert "valid under helm-cli's validator" in result.stderr


@needs_fd
def test_timeout_exits_3() -> None:
    domain_file, problem_file = ipc_problem_path(require_benchmarks(), "barman", "pfile01-001")
    document = plan_json(
        str(domain_file), str(problem_file), "--optimal", "--timeout", "0.5", code=3
    )
    assert document["status"] == "timeout"
    assert document["plan"] is None


UNSOLVABLE_DOMAIN = """(define (domain locked)
  (:requirements :strips)
  (:predicates (key) (open))
  (:action unlock :parameters () :precondition (key) :effect (open)))
"""
UNSOLVABLE_PROBLEM = """(define (problem no-key) (:domain locked)
  (:init) (:goal (open)))
"""


@needs_fd
def test_no_plan_exits_1_with_status(tmp_path: Path) -> None:
    domain, problem = tmp_path / "d.pddl", tmp_path / "p.pddl"
    domain.write_text(UNSOLVABLE_DOMAIN, encoding="utf-8")
    problem.write_text(UNSOLVABLE_PROBLEM, encoding="utf-8")
    result = run("plan", domain, problem)
    assert result.exit_code == 1, (result.stdout, result.stderr)
    assert result.stdout == ""
    assert "no plan: fast-downward (lama-first) ended with status" in result.stderr
    document = plan_json(str(domain), str(problem), code=1)
    assert document["status"] in ("unsolvable", "not-found")


def test_unknown_planner_is_bad_input() -> None:
    result = run("plan", *DEMO, "--planner", "no-such-planner")
    assert result.exit_code == 2
    assert result.stderr.startswith("error: unknown planner 'no-such-planner'")
    assert "Traceback" not in result.stderr
    result = run("plan", *DEMO, "--planner", "no-such-planner", "--optimal")
    assert result.exit_code == 2
    assert "no optimal configuration known" in result.stderr


def test_missing_extra_exits_2_with_hint(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    monkeypatch.setitem(sys.modules, "up_fast_downward", None)  # find_spec → None
    result = run("plan", *DEMO)
    assert result.exit_code == 2
    lines = result.stderr.splitlines()
    assert lines[0] == (
        "error: the planner 'fast-downward' is not installed (no module up_fast_downward)"
    )
    assert EXTRA_HINT in lines[1] and lines[1].startswith("  hint: ")
    assert "Traceback" not in result.stderr
    # foils without --plan need the planner for the robot's plan, and abstract-plan always
    out = tmp_path / "foils"
    robot = str(REPO / "plans" / "rover-battery.plan")
    for extra in ([], ["--generator", "abstract-plan", "--plan", robot]):
        result = run("foils", *DEMO, "-n", "2", "--out", out, *extra)
        assert result.exit_code == 2, (result.stdout, result.stderr)
        assert EXTRA_HINT in result.stderr and "Traceback" not in result.stderr


def test_missing_extra_in_a_real_process() -> None:
    """The real entry point, exit code and stderr, with the extra hidden from the import system."""
    code = (
        "import sys; sys.modules['up_fast_downward'] = None; "
        "from helm_cli.cli.main import main; sys.argv = ['helm-cli', 'plan', *sys.argv[1:]]; "
        "main()"
    )
    result = subprocess.run(
        [sys.executable, "-c", code, *DEMO, "--json"],
        capture_output=True,
        text=True,
        cwd=REPO,
        timeout=120,
        check=False,
    )
    assert result.returncode == 2, result.stderr
    assert result.stdout == ""
    assert result.stderr.startswith("error: the planner 'fast-downward' is not installed")
    assert EXTRA_HINT in result.stderr and "Traceback" not in result.stderr


@needs_fd
def test_json_stdout_is_one_document_in_a_real_process() -> None:
    """UP prints engine credits on stdout unless told not to: --json must stay parseable."""
    result = subprocess.run(
        [sys.executable, "-m", "helm_cli", "plan", *DEMO, "--json"],
        capture_output=True,
        text=True,
        cwd=REPO,
        timeout=120,
        check=False,
    )
    assert result.returncode == 0, result.stderr
    document = json.loads(result.stdout)
    assert document["status"] == "solved" and document["length"] == len(document["plan"])


@needs_fd
def test_timeout_zero_means_no_limit() -> None:
    document = plan_json(*DEMO, "--timeout", "0")  # as for explain and bench: 0 is no limit
    assert document["status"] == "solved"
    assert document["validated"] is True


@needs_fd
def test_foils_without_a_robot_plan_is_an_error_with_a_hint(tmp_path: Path) -> None:
    domain, problem = tmp_path / "d.pddl", tmp_path / "p.pddl"
    domain.write_text(UNSOLVABLE_DOMAIN, encoding="utf-8")
    problem.write_text(UNSOLVABLE_PROBLEM, encoding="utf-8")
    out = tmp_path / "foils"
    result = run("foils", domain, problem, "-n", "1", "--out", out, "--abstract", "key")
    assert result.exit_code == 1, (result.stdout, result.stderr)
    error, hint = result.stderr.splitlines()
    assert error.startswith("error: the robot's plan: no plan: fast-downward")
    assert hint.startswith("  hint: ") and len(hint) > len("  hint: ")
