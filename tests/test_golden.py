"""Golden-file regression for `helm-cli explain --json` on IPC problems (see tests/golden/).

Each case (``tests/golden/regenerate.py``: problem, two foils made by dropping one step of the
stored robot plan, and ℙ) must print exactly the stored JSON, minus ``seconds`` and ``checks``,
and exit with the stored code. After an intended change of output, rebuild the files by hand:
``.venv/bin/python tests/golden/regenerate.py --update``, and review the diff.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from golden.regenerate import (
    CASES,
    PLANS,
    Case,
    golden_path,
    golden_text,
    plan_steps,
    run_case,
    write_foils,
)


@pytest.mark.parametrize("case", CASES, ids=lambda c: c.name)
def test_golden(ipc: Path, tmp_path: Path, case: Case) -> None:
    path = golden_path(case)
    assert path.is_file(), f"no golden file {path.name}: run tests/golden/regenerate.py --update"
    expected = path.read_text(encoding="utf-8")
    actual = golden_text(*run_case(case, ipc, tmp_path))
    assert json.loads(actual) == json.loads(expected)  # a readable diff first
    assert actual == expected  # then byte for byte: key order and formatting too


def test_every_golden_file_has_a_case() -> None:
    names = {c.name for c in CASES}
    stored = {p.stem for p in golden_path(CASES[0]).parent.glob("*.json")}
    assert stored == names


@pytest.mark.parametrize("case", CASES, ids=lambda c: c.name)
def test_golden_foils_drop_one_step(tmp_path: Path, case: Case) -> None:
    steps = plan_steps(PLANS / case.domain / f"{case.problem}.plan")
    for dropped, foil in zip(case.dropped, write_foils(case, tmp_path), strict=True):
        assert plan_steps(foil) == steps[:dropped] + steps[dropped + 1 :]
