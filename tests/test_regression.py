"""``batch --expect`` and ``--write-expected``: the comparison, its diff, the CI regression set.

The committed set (``tests/data/regression/``: 3 problems per IPC domain, ``|F|`` 1 and 2, foils
made by ``helm-cli foils``; rebuilt by ``scripts/make_regression.py``) must match on every
``make test``: a change of any explanation's predicate set or cost, of optimality or of an exit
code fails CI with a readable diff.
"""

from __future__ import annotations

import copy
import json
from pathlib import Path
from typing import Any

import pytest
from click.testing import CliRunner
from hypothesis import given
from hypothesis import strategies as st

from helm_cli.cli.main import cli
from helm_cli.regression.expected import (
    Difference,
    DifferenceKind,
    ExpectedFileError,
    compare,
    expected_record,
    expected_text,
    parse_expected,
)
from helm_cli.render.regression import comparison_text, difference_text

REPO = Path(__file__).resolve().parent.parent
REGRESSION = REPO / "tests" / "data" / "regression"
MANIFEST = REGRESSION / "manifest.jsonl"
EXPECTED = REGRESSION / "expected.jsonl"


def result(line: int, *explanations: tuple[list[str], float], **fields: Any) -> dict[str, Any]:
    """A batch result line as ``batch`` writes it, with the volatile fields filled in."""
    document = {
        "explanations": [
            {"predicates": p, "cost": c, "size": len(p), "updates": [], "foils": []}
            for p, c in explanations
        ],
        "optimal": fields.pop("optimal", True),
        "checks": fields.pop("checks", 17),
        "seconds": fields.pop("seconds", 0.25),
        "message": "",
    }
    return {"line": line, "ok": True, "exit_code": 0, "result": document, **fields}


RUN = [
    result(1, (["have_soil_analysis"], 2), id="a"),
    result(2, (["at", "have_rock_analysis"], 12), (["empty"], 13)),
    {"line": 4, "ok": False, "exit_code": 2, "error": {"message": "no such file"}},
]


def expected_of(results: list[dict[str, Any]]) -> list[dict[str, Any]]:
    return parse_expected(expected_text(results), "expected.jsonl")


# the comparison -------------------------------------------------------------------------------


def test_a_run_matches_its_own_expectations() -> None:
    assert compare(expected_of(RUN), RUN).matches


def test_times_checks_and_messages_are_never_compared() -> None:
    again = copy.deepcopy(RUN)
    again[0]["result"].update(seconds=99.0, checks=1, message="other")
    again[1]["result"]["explanations"][0]["updates"] = [{"name": "x"}]
    assert compare(expected_of(RUN), again).matches


def test_a_changed_cost_is_reported_with_both_values() -> None:
    changed = copy.deepcopy(RUN)
    changed[1]["result"]["explanations"][1]["cost"] = 14
    (difference,) = compare(expected_of(RUN), changed).differences
    assert difference == Difference(2, DifferenceKind.CHANGED, "explanations[2].cost", 13, 14)
    assert difference_text(difference) == "line 2: explanations[2].cost: expected 13, got 14"


def test_a_changed_set_is_reported_as_sets() -> None:
    changed = copy.deepcopy(RUN)
    changed[0]["result"]["explanations"][0]["predicates"] = ["have_image", "calibrated"]
    (difference,) = compare(expected_of(RUN), changed).differences
    assert difference.field == "explanations[1].predicates"
    assert difference.expected == ["have_soil_analysis"]
    assert difference.got == ["calibrated", "have_image"]  # sorted: a set has no order
    assert difference_text(difference) == (
        'line 1 (a): explanations[1].predicates: expected ["have_soil_analysis"], '
        'got ["calibrated", "have_image"]'
    )


def test_the_order_within_a_set_is_not_a_difference() -> None:
    reordered = copy.deepcopy(RUN)
    reordered[1]["result"]["explanations"][0]["predicates"] = ["have_rock_analysis", "at"]
    assert compare(expected_of(RUN), reordered).matches


def test_a_missing_and_an_extra_line_are_differences() -> None:
    run = [RUN[0], RUN[2], result(7, (["full"], 1))]
    differences = compare(expected_of(RUN), run).differences
    assert [(d.line, d.kind) for d in differences] == [
        (2, DifferenceKind.MISSING),
        (7, DifferenceKind.EXTRA),
    ]
    assert difference_text(differences[0]).startswith("line 2: missing")
    assert difference_text(differences[1]).startswith("line 7: extra")


def test_exit_code_optimality_and_explanation_count_are_compared() -> None:
    changed = copy.deepcopy(RUN)
    changed[0]["exit_code"] = 3
    changed[0]["result"]["optimal"] = False
    changed[1]["result"]["explanations"].pop()
    fields = [(d.line, d.field) for d in compare(expected_of(RUN), changed).differences]
    assert fields == [(1, "exit_code"), (1, "optimal"), (2, "explanations (count)")]


def test_integral_costs_equal_their_float_form_but_booleans_are_not_numbers() -> None:
    floats = copy.deepcopy(RUN)
    floats[0]["result"]["explanations"][0]["cost"] = 2.0
    assert compare(expected_of(RUN), floats).matches
    record = expected_of(RUN)
    record[0]["optimal"] = 1
    assert [d.field for d in compare(record, RUN).differences] == ["optimal"]


def test_the_summary_counts_differences_and_lines() -> None:
    changed = copy.deepcopy(RUN)
    changed[0]["exit_code"] = 1
    changed[0]["result"]["optimal"] = False
    text = comparison_text(compare(expected_of(RUN), changed), "e.jsonl")
    assert text.splitlines()[-1] == "expect: 2 difference(s) in 1 of 3 lines against e.jsonl"
    assert comparison_text(compare(expected_of(RUN), RUN), "e.jsonl") == (
        "expect: all 3 lines match e.jsonl"
    )


explanations = st.lists(
    st.tuples(st.lists(st.sampled_from("pqrst"), unique=True), st.integers(0, 9)), max_size=3
)


@given(st.lists(explanations, min_size=1, max_size=5), st.data())
def test_changing_one_cost_gives_exactly_that_difference(
    lines: list[list[tuple[list[str], int]]], data: st.DataObject
) -> None:
    run = [result(i + 1, *e) for i, e in enumerate(lines)]
    assert compare(expected_of(run), run).matches
    candidates = [(i, j) for i, e in enumerate(lines) for j in range(len(e))]
    if not candidates:
        return
    i, j = data.draw(st.sampled_from(candidates))
    changed = copy.deepcopy(run)
    changed[i]["result"]["explanations"][j]["cost"] += data.draw(st.integers(1, 5))
    (difference,) = compare(expected_of(run), changed).differences
    assert (difference.line, difference.field) == (i + 1, f"explanations[{j + 1}].cost")


def test_the_expected_file_is_deterministic_with_sorted_keys() -> None:
    text = expected_text(reversed(RUN))
    assert text == expected_text(RUN)
    first = json.loads(text.splitlines()[0])
    assert list(first) == sorted(first)
    assert first == expected_record(RUN[0])
    assert "seconds" not in text and "checks" not in text


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ('{"line": 1}\nnot json\n', "not JSON"),
        ('{"line": "one"}\n', "integer 'line'"),
        ('{"line": 1}\n{"line": 1}\n', "line 1 is expected twice"),
    ],
)
def test_a_bad_expected_file_names_its_line(text: str, message: str) -> None:
    with pytest.raises(ExpectedFileError, match=message) as error:
        parse_expected(text, "e.jsonl")
    assert error.value.location is not None and error.value.location.file == "e.jsonl"


# the command, on the project's own CI set --------------------------------------------------------


def batch(*args: str) -> tuple[int, str, str]:
    done = CliRunner().invoke(cli, ["batch", *args])
    if done.exception is not None and not isinstance(done.exception, SystemExit):
        raise done.exception
    return done.exit_code, done.stdout, done.stderr


@pytest.fixture
def benchmarks(ipc: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.setenv("HELM_BENCHMARKS", str(ipc.resolve()))
    return ipc


def test_ci_regression_set_matches_the_committed_results(benchmarks: Path) -> None:
    code, stdout, stderr = batch(str(MANIFEST), "--expect", str(EXPECTED))
    assert code == 0, stderr
    assert f"expect: all 30 lines match {EXPECTED}" in stderr
    assert len(stdout.splitlines()) == 30  # the results still go to stdout


def test_ci_set_covers_five_domains_two_foil_counts_and_committed_foils() -> None:
    lines = [json.loads(x) for x in MANIFEST.read_text(encoding="utf-8").splitlines()]
    assert len(lines) == 30
    domains = {line["domain"].split("/")[1] for line in lines}
    assert domains == {"barman", "rovers", "satellite", "sokoban", "woodworking"}
    assert sorted({len(line["foils"]) for line in lines}) == [1, 2]
    for line in lines:
        assert line["domain"].startswith("$HELM_BENCHMARKS/")  # never a copy of IPC files
        for foil in line["foils"]:
            header = (REGRESSION / foil).read_text(encoding="utf-8")
            assert header.startswith("; foil ") and "made by helm-cli foils" in header


def test_write_expected_reproduces_the_committed_file_byte_for_byte(
    benchmarks: Path, tmp_path: Path
) -> None:
    written = tmp_path / "expected.jsonl"
    code, _, stderr = batch(str(MANIFEST), "--jobs", "2", "--write-expected", str(written))
    assert code == 0, stderr
    assert written.read_bytes() == EXPECTED.read_bytes()


def test_expect_reports_each_kind_of_change_and_exits_1(benchmarks: Path, tmp_path: Path) -> None:
    records = [json.loads(x) for x in EXPECTED.read_text(encoding="utf-8").splitlines()]
    records[6]["explanations"][0]["cost"] += 1  # line 7: a changed cost
    records[12]["explanations"][0]["predicates"] = ["calibrated"]  # line 13: a changed set
    del records[18]  # line 19: this run has it, the file does not
    records.append({**records[0], "line": 31, "id": "gone"})  # line 31: expected, not run
    changed = tmp_path / "changed.jsonl"
    changed.write_text("".join(json.dumps(r) + "\n" for r in records), encoding="utf-8")
    code, _, stderr = batch(str(MANIFEST), "--expect", str(changed), "-o", str(tmp_path / "o"))
    assert code == 1
    cost = records[6]["explanations"][0]["cost"]
    assert stderr.splitlines() == [
        f"line 7 (rovers-p01-F1): explanations[1].cost: expected {cost}, got {cost - 1}",
        'line 13 (satellite-p01-pfile1-F1): explanations[1].predicates: expected ["calibrated"],'
        ' got ["have_image"]',
        "line 19 (sokoban-p01-F1): extra: this run has a result the expected file does not",
        "line 31 (gone): missing: expected, but this run has no result for it",
        f"expect: 4 difference(s) in 4 of 31 lines against {changed}",
    ]


def test_a_line_dropped_from_the_manifest_is_missing(benchmarks: Path, tmp_path: Path) -> None:
    text = MANIFEST.read_text(encoding="utf-8").replace('"foils/', f'"{REGRESSION}/foils/')
    lines = text.replace('"../plans/', f'"{REGRESSION.parent}/plans/').splitlines()
    lines[4] = "# line 5 taken out"
    manifest = tmp_path / "dropped.jsonl"
    manifest.write_text("\n".join(lines) + "\n", encoding="utf-8")
    code, _, stderr = batch(str(manifest), "--expect", str(EXPECTED), "-o", str(tmp_path / "o"))
    assert code == 1
    assert stderr.splitlines()[0] == (
        "line 5 (barman-pfile01-003-F1): missing: expected, but this run has no result for it"
    )


def test_expect_and_write_expected_exclude_each_other(tmp_path: Path) -> None:
    code, _, stderr = batch(
        str(MANIFEST), "--expect", str(EXPECTED), "--write-expected", str(tmp_path / "x")
    )
    assert code == 2 and "exclude each other" in stderr


def test_a_bad_expected_file_is_bad_input(tmp_path: Path) -> None:
    bad = tmp_path / "bad.jsonl"
    bad.write_text('{"line": 1}\n{oops\n', encoding="utf-8")
    code, stdout, stderr = batch(str(MANIFEST), "--expect", str(bad))
    assert code == 2 and stdout == ""  # refused before anything runs
    assert stderr.startswith(f"error: {bad}:2: not JSON")
