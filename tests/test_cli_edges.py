"""The command line at its edges, through real processes: every error in one format with a hint
(output paths, click's usage errors, option conflicts, bytes that are not UTF-8, huge lines, batch
manifests), what --timeout 0 and --conflict-budget 0 mean, and words a planning person reads
without the paper (node names, summaries, warnings). Interruptions: ``test_interrupts.py``.
"""

from __future__ import annotations

import json
import pickle
import re
from pathlib import Path

import pytest

from helm_cli.abstraction.consistency import Foil, minimal_abstraction_set
from helm_cli.abstraction.lattice import complete_lattice
from helm_cli.compiling.compiled import CompiledTask, compile_plan_text
from helm_cli.loading.load import load_task
from helm_cli.semantics.abstract import AbstractChecker
from helm_cli.semantics.validation import Semantics
from tests.cli_process import REPO, STDERR_LIMIT, check_error, run
from tests.test_interrupts import N, slow_instance

DOMAIN = REPO / "domains" / "rover-battery.pddl"
PROBLEM = REPO / "problems" / "rover-battery.pddl"
PLAN = REPO / "plans" / "rover-battery.plan"
FOIL = REPO / "foils" / "rover-battery-direct.plan"
LEVELS = REPO / "domains" / "rover-battery-levels.toml"
DATA = REPO / "tests" / "data" / "explain"
GATES = (DATA / "gates-domain.pddl", DATA / "gates-problem.pddl", DATA / "gates-foil.plan")


# output paths: exit 2, the path first, before any input is even read -------------------------


def _output_cases(tmp: Path) -> dict[str, tuple[list[object], str, str]]:
    a_file = tmp / "a-file"
    a_file.write_text("x", encoding="utf-8")
    missing = tmp / "missing-domain.pddl"  # never read: the output path is checked first
    return {
        "dot-in-missing-folder": (
            ["lattice", missing, PROBLEM, "--dot", "/nonexistent/dir/x.dot"],
            "/nonexistent/dir/x.dot: ",
            "does not exist",
        ),
        "dot-is-a-folder": (["lattice", missing, PROBLEM, "--dot", tmp], f"{tmp}: ", "folder"),
        "batch-output-in-missing-folder": (
            ["batch", tmp / "missing.jsonl", "-o", "/nonexistent/dir/o.jsonl"],
            "/nonexistent/dir/o.jsonl: ",
            "does not exist",
        ),
        "abstract-out-in-proc": (
            ["abstract", missing, PROBLEM, "--node", "full_store", "--out", "/proc/nope"],
            "/proc/nope: ",
            "cannot write",
        ),
        "abstract-out-is-a-file": (
            ["abstract", missing, PROBLEM, "--node", "full_store", "--out", a_file],
            f"{a_file}: ",
            "is a file, not a folder",
        ),
        "abstract-out-below-a-file": (
            ["abstract", missing, PROBLEM, "--node", "full_store", "--out", a_file / "sub"],
            f"{a_file / 'sub'}: ",
            "is a file, not a folder",
        ),
    }


CASE_NAMES = list(_output_cases(Path("/tmp")))


@pytest.mark.parametrize("name", CASE_NAMES)
def test_unwritable_output_is_refused_before_any_work(tmp_path: Path, name: str) -> None:
    args, starts, needle = _output_cases(tmp_path)[name]
    check_error(run(*args), starts, needle)


def test_abstract_creates_a_missing_output_folder(tmp_path: Path) -> None:
    out = tmp_path / "new" / "folder"
    result = run("abstract", DOMAIN, PROBLEM, "--node", "full_store", "--out", out)
    assert result.returncode == 0, result.stderr
    assert (out / "domain.pddl").is_file() and (out / "problem.pddl").is_file()


# click's usage errors in the project's format -----------------------------------------------


USAGE = {
    "folder-as-domain": (["validate", REPO / "domains", PROBLEM, PLAN], "domains: ", "folder"),
    "folder-as-plan": (["validate", DOMAIN, PROBLEM, REPO / "plans"], "", "is a folder"),
    "unknown-method": (["explain", DOMAIN, PROBLEM, FOIL, "--method", "dfs"], "", "ihs"),
    "unknown-option": (["explain", DOMAIN, PROBLEM, FOIL, "--bogus"], "no such option", ""),
    "missing-argument": (["explain", DOMAIN, PROBLEM], "missing argument FOILS", "usage:"),
    "unknown-command": (["explian"], "no such command 'explian'", "explain"),
    "not-a-number": (["explain", DOMAIN, PROBLEM, FOIL, "-k", "two"], "invalid value", "-k"),
    "option-without-value": (["lattice", DOMAIN, PROBLEM, "--dot"], "option '--dot'", "--dot"),
    "extra-argument": (["abstract", DOMAIN, PROBLEM, FOIL, "--out", "x"], "too many", "usage:"),
}


@pytest.mark.parametrize("name", list(USAGE))
def test_usage_errors_in_the_project_format(name: str) -> None:
    args, starts, needle = USAGE[name]
    error, hint = check_error(run(*args), starts if name != "folder-as-domain" else "")
    assert needle in error + hint
    if name == "folder-as-domain":
        assert error.startswith(f"error: {REPO / 'domains'}: is a folder")


def test_unknown_option_suggests_the_close_one() -> None:
    _, hint = check_error(run("explain", DOMAIN, PROBLEM, FOIL, "--usr", "x"))
    assert "did you mean --user" in hint


# every error has a hint, option conflicts and bad values included ----------------------------


def _costs(tmp: Path, text: str) -> Path:
    path = tmp / "costs.toml"
    path.write_text(text, encoding="utf-8")
    return path


HINTED = {
    "k-zero": (["-k", "0"], "-k must be at least 1"),
    "negative-timeout": (["--timeout", "-1"], "--timeout must be a non-negative"),
    "json-and-markdown": (["--json", "--markdown"], "--json and --markdown cannot be combined"),
    "heuristic-without-astar": (["--heuristic", "paper"], "--heuristic only applies with"),
    "negative-conflict-budget": (["--conflict-budget", "-1"], "--conflict-budget"),
    "costs-and-cost-model": (["--costs", "{costs}", "--cost-model", "unit"], "cannot be combined"),
    "negative-cost": (["--costs", "{costs}"], "must be a finite non-negative number"),
    "seed-alone": (["--seed", "3"], "--seed only applies to --abstract-random"),
}


@pytest.mark.parametrize("name", list(HINTED))
def test_every_error_has_a_hint(tmp_path: Path, name: str) -> None:
    costs = _costs(tmp_path, "empty_store = -1\n")
    options, message = HINTED[name]
    args = [str(o).format(costs=costs) for o in options]
    error, _ = check_error(run("explain", DOMAIN, PROBLEM, FOIL, *args))
    assert message in error


def test_batch_jobs_below_one_is_an_error(tmp_path: Path) -> None:
    error, _ = check_error(run("batch", tmp_path / "m.jsonl", "--jobs", "0"))
    assert "--jobs" in error and "0" in error


def test_abstract_lattice_without_level_is_an_error(tmp_path: Path) -> None:
    args = ["--node", "full_store", "--lattice", LEVELS, "--out", tmp_path / "o"]
    error, _ = check_error(run("abstract", DOMAIN, PROBLEM, *args))
    assert "--lattice only applies with --level" in error


# --timeout 0 and --conflict-budget 0: no limit, both --------------------------------------------


@pytest.mark.parametrize("option", [("--timeout", "0"), ("--conflict-budget", "0")])
def test_zero_means_no_limit(option: tuple[str, str]) -> None:
    result = run("explain", *GATES, "--abstract", "r,s,t", "--method", "blind", *option, "--json")
    assert result.returncode == 0, result.stderr
    doc = json.loads(result.stdout)
    assert doc["optimal"] is True and doc["stopped"] is False
    assert doc["explanations"][0]["predicates"] == ["s", "t"]


def test_help_says_what_zero_means() -> None:
    text = " ".join(run("explain", "--help").stdout.split())
    assert "(0: no limit)" in text  # --timeout
    assert "(0: no limit, like --timeout 0)" in text  # --conflict-budget


# bytes that are not UTF-8: line and column, ignored in comments, a hint for the file kind -------


def _with_byte(tmp: Path, source: Path, name: str, line: int, insert: bytes) -> Path:
    lines = source.read_bytes().split(b"\n")
    lines[line - 1] = insert + lines[line - 1]
    path = tmp / name
    path.write_bytes(b"\n".join(lines))
    return path


def test_bad_byte_in_pddl_is_located_by_line_and_column(tmp_path: Path) -> None:
    domain = _with_byte(tmp_path, DOMAIN, "domain.pddl", 4, b"  caf\xc3\xa9 \xff")
    error, hint = check_error(run("validate", domain, PROBLEM, PLAN), f"{domain}:4:8: ")
    assert "0xff" in error and "not UTF-8" in error
    assert "PDDL" in hint and "';' comments" in hint


def test_bad_bytes_in_comments_are_not_an_error(tmp_path: Path) -> None:
    lines = DOMAIN.read_bytes().split(b"\n")
    lines[0] = b"; r\xe9sum\xe9 (latin-1) " + lines[0]  # a whole-line comment
    lines[3] += b" ; \xff\xfe after code on the same line"
    domain = tmp_path / "domain.pddl"
    domain.write_bytes(b"\n".join(lines))
    plan = tmp_path / "robot.plan"
    plan.write_bytes(PLAN.read_bytes() + b"; \xff written by a latin-1 tool\n")
    result = run("validate", domain, PROBLEM, plan)
    assert result.returncode == 0, result.stderr
    assert "valid" in result.stdout


@pytest.mark.parametrize(
    ("kind", "hint_word"),
    [("plan", "plan file"), ("manifest", "manifest"), ("lattice", "lattice file")],
)
def test_bad_byte_hint_fits_the_file_kind(tmp_path: Path, kind: str, hint_word: str) -> None:
    if kind == "plan":
        path = _with_byte(tmp_path, PLAN, "bad.plan", 2, b"\xff")
        args: list[object] = ["validate", DOMAIN, PROBLEM, path]
    elif kind == "manifest":
        path = tmp_path / "m.jsonl"
        path.write_bytes(b'# runs\n{"domain": "d\xff.pddl"}\n')
        args = ["batch", path]
    else:
        path = _with_byte(tmp_path, LEVELS, "levels.toml", 2, b"\xff")
        args = ["lattice", DOMAIN, PROBLEM, FOIL, "--lattice", path]
    error, hint = check_error(run(*args), f"{path}:2:")
    assert "not UTF-8" in error
    assert hint_word in hint


# a quoted line is cut: a 5 MB one-line plan does not put 5 MB on stderr -------------------------


def test_huge_one_line_plan_gives_a_short_error(tmp_path: Path) -> None:
    plan = tmp_path / "huge.plan"
    plan.write_text("(navigate rover0 w0 w1) " * 220_000, encoding="utf-8")  # ~5 MB
    assert plan.stat().st_size > 5_000_000
    result = run("validate", DOMAIN, PROBLEM, plan)
    error, _ = check_error(result, f"{plan}:1:1: ")
    assert "more characters" in error
    assert len(result.stderr.encode()) < STDERR_LIMIT


# batch manifest errors: line, field, hint -------------------------------------------------------


def test_batch_manifest_errors_name_line_field_and_hint(tmp_path: Path) -> None:
    good = {"domain": str(DOMAIN), "problem": str(PROBLEM), "foils": [str(FOIL)]}
    lines = [
        "# comment",
        "{not json",
        json.dumps({**good, "colour": "red"}),
        json.dumps({**good, "k": "two"}),
        json.dumps({"domain": str(DOMAIN), "problem": str(PROBLEM)}),
        json.dumps({**good, "k": 0}),
        json.dumps({**good, "domain": "missing.pddl"}),
    ]
    manifest = tmp_path / "m.jsonl"
    manifest.write_text("\n".join(lines) + "\n", encoding="utf-8")
    result = run("batch", manifest)
    assert result.returncode == 1, result.stderr
    errors = {r["line"]: r["error"] for r in map(json.loads, result.stdout.splitlines())}
    assert sorted(errors) == [2, 3, 4, 5, 6, 7]
    assert errors[2]["location"] == f"{manifest}:2:2"
    assert errors[3]["location"] == f"{manifest}:3:{lines[2].index('colour')}"
    k_column = lines[3].index('"k"') + 1
    assert errors[4]["location"] == f"{manifest}:4:{k_column}"
    assert errors[5]["location"] == f"{manifest}:5"
    assert errors[6]["location"] == f"{manifest}:6"  # -k 0: the line, then the message
    assert errors[7]["location"] == str(tmp_path / "missing.pddl")  # the file itself
    assert all(e["hint"] for e in errors.values()), errors


# words ------------------------------------------------------------------------------------------


def test_lattice_names_nodes_and_prints_each_fact_once() -> None:
    result = run("lattice", DOMAIN, PROBLEM, FOIL, "--abstract", "battery_level_above_75_perc")
    assert result.returncode == 0, result.stderr
    out = result.stdout
    assert "the robot's model (knows everything)" in out
    assert "top (knows none of ℙ)" in out
    failure = "(battery_level_above_75_perc rover0) being false"
    assert out.count(failure) == 1, out
    assert "fails in the robot's model" in out


def test_custom_lattice_warning_says_any_one_of() -> None:
    result = run("lattice", DOMAIN, PROBLEM, FOIL, "--lattice", LEVELS)
    assert "by learning any one of empty_store, full_store" in result.stdout
    assert "operator (does not know battery_level_above_75_perc)" in result.stdout


def test_user_level_that_already_sees_the_foil_fail() -> None:
    result = run("explain", DOMAIN, PROBLEM, FOIL, "--lattice", LEVELS, "--user", "storage-naive")
    assert result.returncode == 1, result.stderr
    out = result.stdout
    assert "invalid-for-user: already fails for storage-naive" in out
    assert "invalid in every node" not in out
    assert "minimal abstraction set: empty" not in out
    assert "storage-naive (does not know empty_store, full_store)" in out


def test_long_lists_are_summarised_and_verbose_lists_all(tmp_path: Path) -> None:
    domain, problem, foils, predicates = slow_instance(tmp_path)
    args = ["explain", domain, problem, *foils, "--abstract", predicates]
    short = run(*args).stdout
    blocked = re.findall(r"^ {4}step \d+ \(use-q\d+\) cannot apply", short, re.MULTILINE)
    assert len(blocked) == 8
    assert f"... and {N - 8} more blocked steps (--verbose lists them)" in short
    full = run(*args, "--verbose").stdout
    assert len(re.findall(r"^ {4}step \d+ \(use-q\d+\)", full, re.MULTILINE)) == N
    assert "more blocked steps" not in full
    top = re.search(r"minimal abstraction set: (.*)", short)
    assert top and "top (knows none of ℙ: r, s, t," in top[1] and "and 18 more" in top[1]
    assert f"q{N}" in re.search(r"minimal abstraction set: (.*)", full)[1]  # type: ignore[index]


def test_literals_are_separated_by_commas() -> None:
    result = run("validate", *GATES, "--semantics", "strict")
    assert "unmet precondition (r), (s)" in result.stdout


def test_foil_for_another_problem_is_warned_about(tmp_path: Path) -> None:
    problem = tmp_path / "other-problem.pddl"
    text = PROBLEM.read_text(encoding="utf-8")
    problem.write_text(
        text.replace("(can_traverse rover0 w0 w1) (can_traverse rover0 w1 w0)", ""),
        encoding="utf-8",
    )
    foil = tmp_path / "detour.plan"
    foil.write_text(
        "(navigate rover0 w0 w1)\n(navigate rover0 w1 w0)\n(navigate rover0 w0 w1)\n"
        "(sample_rock rover0 store0 w1)\n",
        encoding="utf-8",
    )
    result = run("explain", DOMAIN, problem, foil, "--json")
    doc = json.loads(result.stdout)
    [warning] = doc["warnings"]
    assert "3 of its 4 steps can never apply" in warning and "another problem" in warning
    text_out = run("explain", DOMAIN, problem, foil).stdout
    assert text_out.startswith("warning: ")


def test_the_warning_survives_pickling(tmp_path: Path) -> None:
    """The warnings are worded when first read (a search never reads them); a batch worker's
    result crosses to the parent process pickled, and must carry them made."""
    problem = tmp_path / "other-problem.pddl"
    text = PROBLEM.read_text(encoding="utf-8")
    problem.write_text(text.replace("(can_traverse rover0 w0 w1)", ""), encoding="utf-8")
    compiled = CompiledTask(load_task(DOMAIN, problem))
    steps = "(navigate rover0 w0 w1)\n" * 3 + "(sample_rock rover0 store0 w1)\n"
    foil = Foil("detour", compile_plan_text(compiled, steps, "detour.plan")[0])
    lattice = complete_lattice(compiled, ("at",))
    result = minimal_abstraction_set(lattice, AbstractChecker(compiled, Semantics.NOOP), [foil])
    copy = pickle.loads(pickle.dumps(result))
    [warning] = copy.warnings
    assert "3 of its 4 steps can never apply" in warning
    assert copy.warnings == result.warnings and copy.foils == result.foils


def test_fond_abstract_domain_given_to_validate_hints_at_strict(tmp_path: Path) -> None:
    out = tmp_path / "fond"
    made = run("abstract", DOMAIN, PROBLEM, "--node", "battery_level_above_75_perc", "--out", out)
    assert made.returncode == 0, made.stderr
    _, hint = check_error(run("validate", out / "domain.pddl", out / "problem.pddl", PLAN))
    assert "abstract ... --semantics strict" in hint


def test_progress_never_reaches_a_pipe() -> None:
    result = run("explain", *GATES, "--abstract", "r,s,t", "--method", "blind", "--json")
    assert result.returncode == 0
    assert result.stderr == ""
    json.loads(result.stdout)
