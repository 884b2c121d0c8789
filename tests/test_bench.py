"""`helm-cli bench`: the paper's table on a tiny suite (the first problem of each domain, |F| = 1).

What is checked does not come from the bench code: averages are recomputed here from runs.json
and compared with table.md and runs.csv; the optimal methods must agree with each other and
greedy may never beat them; every explanation and every foil is re-checked with the semantics
layer directly; records must not depend on --jobs or PYTHONHASHSEED; timeouts must show up.
"""

from __future__ import annotations

import builtins
import csv
import importlib.util
import json
import os
import re
import shutil
import subprocess
import sys
from collections import defaultdict
from pathlib import Path
from statistics import fmean
from typing import Any

import pytest
from click.testing import CliRunner, Result
from conftest import PLANS, REPO, require_benchmarks

from helm_cli.benchmarks import plot
from helm_cli.benchmarks.paper import PAPER
from helm_cli.benchmarks.records import Phases, RunRecord, RunStatus
from helm_cli.benchmarks.render import table_markdown
from helm_cli.benchmarks.summary import summarise
from helm_cli.cli.main import cli
from helm_cli.compiling.compiled import CompiledTask, compile_plan
from helm_cli.loading.load import load_task
from helm_cli.loading.plans import read_plan
from helm_cli.semantics.abstract import AbstractChecker, Verdict
from helm_cli.semantics.validation import Semantics, is_valid

DOMAINS = ("barman", "rovers", "satellite", "woodworking", "sokoban")
METHODS = ("blind", "astar", "greedy", "ihs")
FIRST = {
    "barman": "pfile01-001",
    "rovers": "p01",
    "satellite": "p01-pfile1",
    "woodworking": "p01",
    "sokoban": "p01",
}
TINY = ("--problems", "1", "--foils", "1", "--plans", str(PLANS))


def bench(out: Path, *args: str, env: dict[str, str] | None = None) -> Result:
    return CliRunner().invoke(cli, ["bench", *TINY, "--out", str(out), *args], env=env)


@pytest.fixture(scope="module")
def tiny(tmp_path_factory: pytest.TempPathFactory) -> Path:
    require_benchmarks()
    out = tmp_path_factory.mktemp("bench")
    result = bench(out, "--json")
    assert result.exit_code == 0, (result.stdout, result.stderr)
    summary = json.loads(result.stdout)
    assert summary["schema"] == "helm-cli/bench/1"
    assert summary["runs"] == len(DOMAINS) * len(METHODS)
    return out


def runs(out: Path) -> list[dict[str, Any]]:
    document = json.loads((out / "runs.json").read_text())
    assert document["schema"] == "helm-cli/bench/1"
    records: list[dict[str, Any]] = document["runs"]
    return records


def section(text: str, title: str) -> list[dict[str, str]]:
    """The rows of the first Markdown table after the heading ``## title``, by column header."""
    after = text.split(f"## {title}\n", 1)[1].split("\n## ", 1)[0]
    table = [line for line in after.splitlines() if line.startswith("|")]
    header = _cells(table[0])
    return [dict(zip(header, _cells(row), strict=True)) for row in table[2:]]


def _cells(line: str) -> list[str]:
    return [c.strip() for c in re.split(r"(?<!\\)\|", line.strip())[1:-1]]


def test_every_domain_gets_a_row_with_all_methods(tiny: Path) -> None:
    records = runs(tiny)
    assert {(r["domain"], r["method"]) for r in records} == {
        (d, m) for d in DOMAINS for m in METHODS
    }
    for r in records:
        assert r["status"] in {"optimal", "feasible"}, r
        assert r["foil_count"] == 1 and len(r["foils"]) == 1
        assert r["inputs"]["plan_source"] == "stored"
        assert set(r["seconds"]) == {"loading", "foils", "mmin", "search"}
        assert len(r["predicates"]) >= 1


def test_table_averages_are_those_of_runs_json(tiny: Path) -> None:
    records = runs(tiny)
    rows = section((tiny / "table.md").read_text(), "Ours")
    assert len(rows) == len(DOMAINS)
    names = {
        "Barman": "barman",
        "Rover": "rovers",
        "Satellite": "satellite",
        "Woodworking": "woodworking",
        "Sokoban": "sokoban",
    }
    for row in rows:
        mine = [r for r in records if r["domain"] == names[row["Domain"]]]
        assert float(row["\\|ℙ\\|"]) == pytest.approx(
            fmean(len(r["predicates"]) for r in mine), abs=0.005
        )
        assert float(row["C_ℙ"]) == pytest.approx(
            fmean(r["predicates_cost"] for r in mine), abs=0.005
        )
        for method in METHODS:
            done = [r for r in mine if r["method"] == method]
            assert float(row[f"{method} cost"]) == pytest.approx(
                fmean(r["cost"] for r in done), abs=0.005
            )
            assert float(row[f"{method} size"]) == pytest.approx(
                fmean(r["size"] for r in done), abs=0.005
            )
            timed = fmean(r["seconds"]["mmin"] + r["seconds"]["search"] for r in done) * 1000
            assert float(row[f"{method} ms"]) == pytest.approx(timed, abs=0.005)


def test_csv_has_one_row_per_json_record(tiny: Path) -> None:
    records = runs(tiny)
    with open(tiny / "runs.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == len(records)
    for row, record in zip(rows, records, strict=True):
        assert (row["domain"], row["problem"], row["method"], row["status"]) == (
            record["domain"],
            record["problem"],
            record["method"],
            record["status"],
        )
        assert float(row["cost"]) == record["cost"]
        assert row["predicates"].split() == record["predicates"]
        assert float(row["seconds_search"]) == pytest.approx(record["seconds"]["search"])


def test_optimal_methods_agree_and_greedy_never_beats_them(tiny: Path) -> None:
    by_problem: dict[str, dict[str, dict[str, Any]]] = defaultdict(dict)
    for r in runs(tiny):
        by_problem[f"{r['domain']}/{r['problem']}"][r["method"]] = r
    for name, methods in by_problem.items():
        assert methods["ihs"]["status"] == methods["blind"]["status"] == "optimal", name
        optimum = methods["ihs"]["cost"]
        assert methods["blind"]["cost"] == optimum, name
        # the paper's heuristic is inadmissible: never proven, never below the optimum
        assert methods["astar"]["status"] == "feasible" and methods["astar"]["cost"] >= optimum
        assert methods["greedy"]["cost"] >= optimum, name


def test_foils_and_explanations_hold_when_checked_directly(tiny: Path) -> None:
    for r in runs(tiny):
        if r["method"] != "ihs":
            continue
        compiled = CompiledTask(load_task(r["inputs"]["domain"], r["inputs"]["problem"]))
        checker = AbstractChecker(compiled, Semantics.NOOP)
        top = compiled.predicate_mask(r["predicates"])
        revealed = compiled.predicate_mask(r["explanation"])
        robot = compile_plan(compiled, read_plan(r["inputs"]["plan"]))
        assert is_valid(compiled, robot, Semantics.NOOP)
        for foil in r["foils"]:
            actions = compile_plan(compiled, read_plan(tiny / foil))
            assert checker.check(actions, 0).verdict is Verdict.INVALID
            assert checker.check(actions, top).verdict is Verdict.VALID
            assert checker.check(actions, top & ~revealed).verdict is Verdict.INVALID


def _without_times(out: Path) -> list[dict[str, Any]]:
    return [{k: v for k, v in r.items() if k != "seconds"} for r in runs(out)]


def test_records_do_not_depend_on_jobs(tiny: Path, tmp_path: Path) -> None:
    result = bench(tmp_path, "--jobs", "2")
    assert result.exit_code == 0, result.stderr
    assert _without_times(tmp_path) == _without_times(tiny)
    foils = sorted(p.relative_to(tmp_path) for p in (tmp_path / "foils").rglob("*.plan"))
    assert foils == sorted(p.relative_to(tiny) for p in (tiny / "foils").rglob("*.plan"))
    for foil in foils:
        assert (tmp_path / foil).read_bytes() == (tiny / foil).read_bytes()


def test_records_do_not_depend_on_pythonhashseed(tiny: Path, tmp_path: Path) -> None:
    env = {**os.environ, "PYTHONHASHSEED": "12345"}
    command = [
        sys.executable,
        "-m",
        "helm_cli",
        "bench",
        *TINY,
        "--out",
        str(tmp_path),
        "--methods",
        "greedy,ihs",
    ]
    done = subprocess.run(command, env=env, capture_output=True, text=True, cwd=REPO, timeout=120)
    assert done.returncode == 0, done.stderr
    expected = [r for r in _without_times(tiny) if r["method"] in {"ihs", "greedy"}]
    for got, want in zip(_without_times(tmp_path), expected, strict=True):
        assert {k: v for k, v in got.items() if v != want[k]} == {}, want


def test_timeouts_are_reported_not_hidden(tmp_path: Path) -> None:
    require_benchmarks()
    # a microsecond: every search runs out (0 would mean no limit, as for explain)
    result = bench(tmp_path, "--timeout", "0.000001", "--methods", "blind,ihs", "--json")
    assert result.exit_code == 0, result.stderr
    summary = json.loads(result.stdout)
    records = runs(tmp_path)
    assert summary["timeouts"] == sum(r["status"] == "timeout" for r in records) > 0
    for r in records:
        assert r["status"] == "timeout" and r["cost"] is not None  # the incumbent, kept
    rows = section((tmp_path / "table.md").read_text(), "Optimality and timeouts")
    assert all(row["blind timeouts"] == "1" and row["ihs proven optimal"] == "0/1" for row in rows)


def test_timeout_zero_means_no_limit(tmp_path: Path) -> None:
    require_benchmarks()
    result = bench(tmp_path, "--timeout", "0", "--methods", "ihs", "--json")
    assert result.exit_code == 0, result.stderr
    assert json.loads(result.stdout)["timeouts"] == 0
    records = runs(tmp_path)
    assert records and all(r["status"] == "optimal" for r in records), records
    assert "no time limit (--timeout 0)" in (tmp_path / "table.md").read_text()


def test_an_unwritable_out_is_refused_before_any_run(tmp_path: Path) -> None:
    blocker = tmp_path / "a-file"
    blocker.write_text("", encoding="utf-8")
    result = CliRunner().invoke(cli, ["bench", *TINY, "--out", str(blocker / "out")])
    assert result.exit_code == 2
    assert result.stderr.startswith(f"error: {blocker / 'out'}: {blocker} is a file, not a folder")
    assert "  hint: " in result.stderr


def test_without_matplotlib_everything_but_the_plot_is_written(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    require_benchmarks()
    real_import = builtins.__import__

    def no_matplotlib(name: str, *args: Any, **kwargs: Any) -> Any:
        if name == "matplotlib" or name.startswith("matplotlib."):
            raise ImportError("No module named 'matplotlib'")
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_matplotlib)
    assert not plot.plot_available()
    result = bench(tmp_path, "--methods", "greedy,ihs")
    assert result.exit_code == 0, result.stderr
    assert {p.name for p in tmp_path.iterdir()} >= {"table.md", "runs.csv", "runs.json"}
    assert not (tmp_path / "greedy.png").exists()
    assert "helm-cli[plots]" in result.stderr


@pytest.mark.skipif(importlib.util.find_spec("matplotlib") is None, reason="needs helm-cli[plots]")
def test_plot_is_a_png(tiny: Path) -> None:
    assert (tiny / "greedy.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_missing_benchmarks_is_bad_input(tmp_path: Path) -> None:
    result = bench(tmp_path, env={"HELM_BENCHMARKS": str(tmp_path / "nowhere")})
    assert result.exit_code == 2
    assert result.stderr.startswith("error: ") and "hint: set HELM_BENCHMARKS" in result.stderr
    assert "Traceback" not in result.stderr


def test_missing_planner_is_bad_input_naming_the_extra(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    require_benchmarks()
    monkeypatch.setattr("helm_cli.cli.bench.planner_available", lambda: False)
    result = CliRunner().invoke(cli, ["bench", "--problems", "1", "--out", str(tmp_path)])
    assert result.exit_code == 2, result.stderr
    assert "helm-cli[planners]" in result.stderr


@pytest.mark.parametrize(
    ("option", "value"), [("--foils", "0"), ("--foils", "a"), ("--methods", "dfs")]
)
def test_bad_options(tmp_path: Path, option: str, value: str) -> None:
    result = bench(tmp_path, option, value)
    assert result.exit_code == 2 and result.stderr.startswith("error: ")


@pytest.mark.skipif(
    importlib.util.find_spec("up_fast_downward") is None, reason="needs helm-cli[planners]"
)
def test_robot_plans_are_planned_once_then_cached(tmp_path: Path) -> None:
    """Stored plans for every domain but rovers: only rovers p01 (0.3 s for lama) is planned."""
    require_benchmarks()
    stored = tmp_path / "stored"
    for domain, problem in FIRST.items():
        if domain != "rovers":
            (stored / domain).mkdir(parents=True)
            shutil.copy(PLANS / domain / f"{problem}.plan", stored / domain)
    out = tmp_path / "out"
    args = ["bench", "--problems", "1", "--foils", "1", "--methods", "greedy"]
    args += ["--plans", str(stored), "--out", str(out)]
    first = CliRunner().invoke(cli, args)
    assert first.exit_code == 0, first.stderr
    sources = {r["domain"]: r["inputs"]["plan_source"] for r in runs(out)}
    assert sources == {**dict.fromkeys(FIRST, "stored"), "rovers": "planner"}
    second = CliRunner().invoke(cli, args)
    assert second.exit_code == 0, second.stderr
    assert {r["domain"]: r["inputs"]["plan_source"] for r in runs(out)}["rovers"] == "cache"
    plan = out / "plans" / "rovers" / "p01.plan"
    compiled = CompiledTask(
        load_task(*(require_benchmarks() / "rovers" / f for f in ("domain.pddl", "p01.pddl")))
    )
    assert is_valid(compiled, compile_plan(compiled, read_plan(plan)), Semantics.NOOP)


def _record(
    domain: str, problem: str, method: str, status: RunStatus, cost: float | None
) -> RunRecord:
    return RunRecord(
        domain,
        problem,
        "d",
        "p",
        "plan",
        "stored",
        1,
        ("a", "b"),
        7.0,
        2,
        1,
        ("f",),
        method,
        "",
        status,
        cost,
        None if cost is None else 1,
        (),
        3,
        Phases(0.1, 0.2, 0.001, 0.002),
    )


def test_summary_counts_timeouts_and_compares_greedy_with_the_optimum() -> None:
    records = [
        _record("rovers", "p01", "ihs", RunStatus.OPTIMAL, 4.0),
        _record("rovers", "p01", "greedy", RunStatus.FEASIBLE, 5.0),
        _record("rovers", "p01", "blind", RunStatus.TIMEOUT, 6.0),
        _record("rovers", "p02", "ihs", RunStatus.OPTIMAL, 6.0),
        _record("rovers", "p02", "greedy", RunStatus.FEASIBLE, 6.0),
        _record("rovers", "p02", "blind", RunStatus.OPTIMAL, 6.0),
        _record("rovers", "p03", "ihs", RunStatus.NO_FOILS, None),
        _record("rovers", "p03", "greedy", RunStatus.NO_FOILS, None),
        _record("rovers", "p03", "blind", RunStatus.NO_FOILS, None),
    ]
    (row,) = summarise(records, ["rovers"], [1], ["blind", "greedy", "ihs"])
    assert (row.problems, row.skipped) == (2, 1)
    blind = row.method("blind")
    assert blind is not None and (blind.timeouts, blind.optimal, blind.cost) == (1, 1, 6.0)
    assert row.greedy_gap == pytest.approx(11 / 10 - 1)
    text = table_markdown((row,), ["blind", "greedy", "ihs"], "conditions")
    assert "| Rover | 1 | 1 (0) | 1/2 | 1 |" in text


def test_paper_figures_are_printed_the_right_way_round(tiny: Path) -> None:
    text = (tiny / "table.md").read_text()
    assert "wrong way round" in text
    (rover,) = [
        r
        for r in section(text, "The paper's figures (Figure 3), beside ours")
        if r["Domain"] == "Rover"
    ]
    assert (rover["\\|ℙ\\|"], rover["C_ℙ"]) == ("12", "168.66")
    assert PAPER[("rovers", 1)].predicates == 12
