"""What a batch line is compared on, and the comparison: pure functions over JSON values.

Only what an explanation *is* is compared, never how long it took or how much work it was:
per line its ``id``, ``ok``, ``exit_code``, ``optimal`` and, in rank order, each explanation's
predicate set (sorted, since a set has no order) and cost. Lines are matched by their line
number in the manifest; a line on one side only is a difference too.
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from enum import Enum
from typing import Any

from helm_cli.errors import HelmError, SourceLocation

COMPARED = ("id", "ok", "exit_code", "optimal", "explanations")


class DifferenceKind(Enum):
    CHANGED = "changed"  # a compared field has another value
    MISSING = "missing"  # the expected file has the line, this run does not
    EXTRA = "extra"  # this run has the line, the expected file does not


@dataclass(frozen=True)
class Difference:
    line: int
    kind: DifferenceKind
    field: str = ""  # e.g. "exit_code", "explanations[1].cost" (1-based, as explain ranks them)
    expected: Any = None
    got: Any = None
    id: str | None = None


@dataclass(frozen=True)
class Comparison:
    lines: int  # lines on either side
    differences: tuple[Difference, ...]

    @property
    def matches(self) -> bool:
        return not self.differences

    @property
    def differing_lines(self) -> int:
        return len({d.line for d in self.differences})


class ExpectedFileError(HelmError):
    """The expected-results file cannot be read as what ``--write-expected`` writes."""

    kind = "expected"


def expected_record(result: Mapping[str, Any]) -> dict[str, Any]:
    """The compared fields of one batch result line (``{"line", "ok", "exit_code", ...}``)."""
    document = result.get("result") or {}
    return {
        "line": result["line"],
        "id": result.get("id"),
        "ok": result["ok"],
        "exit_code": result["exit_code"],
        "optimal": document.get("optimal"),
        "explanations": [
            {"predicates": sorted(e["predicates"]), "cost": e["cost"]}
            for e in document.get("explanations", [])
        ],
    }


def expected_text(results: Iterable[Mapping[str, Any]]) -> str:
    """The file ``--write-expected`` writes: one record per line, by line number, sorted keys."""
    records = sorted((expected_record(r) for r in results), key=lambda r: r["line"])
    return "".join(json.dumps(r, sort_keys=True) + "\n" for r in records)


def parse_expected(text: str, path: str) -> list[dict[str, Any]]:
    records: list[dict[str, Any]] = []
    seen: set[int] = set()
    for number, line in enumerate(text.splitlines(), start=1):
        if not line.strip():
            continue
        where = SourceLocation(path, number)
        try:
            record = json.loads(line)
        except json.JSONDecodeError as exc:
            raise ExpectedFileError(
                f"not JSON: {exc.msg}", where, "write it with 'helm-cli batch --write-expected'"
            ) from None
        if not isinstance(record, dict) or not isinstance(record.get("line"), int):
            raise ExpectedFileError(
                "each line must be a JSON object with an integer 'line'",
                where,
                "write it with 'helm-cli batch --write-expected'",
            )
        if record["line"] in seen:
            raise ExpectedFileError(f"line {record['line']} is expected twice", where, None)
        seen.add(record["line"])
        records.append(record)
    return records


def compare(
    expected: Sequence[Mapping[str, Any]], results: Sequence[Mapping[str, Any]]
) -> Comparison:
    want = {r["line"]: r for r in expected}
    got = {r["line"]: expected_record(r) for r in results}
    differences: list[Difference] = []
    for line in sorted(want.keys() | got.keys()):
        if line not in got:
            differences.append(Difference(line, DifferenceKind.MISSING, id=want[line].get("id")))
        elif line not in want:
            differences.append(Difference(line, DifferenceKind.EXTRA, id=got[line].get("id")))
        else:
            name = want[line].get("id") or got[line].get("id")
            for field in COMPARED:
                for path, a, b in _changes(field, want[line].get(field), got[line].get(field)):
                    differences.append(Difference(line, DifferenceKind.CHANGED, path, a, b, name))
    return Comparison(len(want.keys() | got.keys()), tuple(differences))


def _changes(path: str, expected: Any, got: Any) -> list[tuple[str, Any, Any]]:
    """The leaves where two JSON values differ, named by path; lists of dicts item by item."""
    if isinstance(expected, list) and isinstance(got, list) and _all_dicts(expected + got):
        out: list[tuple[str, Any, Any]] = []
        if len(expected) != len(got):
            out.append((f"{path} (count)", len(expected), len(got)))
        for rank, (a, b) in enumerate(zip(expected, got, strict=False), start=1):
            out += _changes(f"{path}[{rank}]", a, b)
        return out
    if isinstance(expected, dict) and isinstance(got, dict):
        out = []
        for key in sorted(expected.keys() | got.keys()):
            out += _changes(f"{path}.{key}", expected.get(key), got.get(key))
        return out
    return [] if _same(expected, got) else [(path, expected, got)]


def _all_dicts(values: list[Any]) -> bool:
    return all(isinstance(v, dict) for v in values)


def _same(a: Any, b: Any) -> bool:
    # JSON does not distinguish 2 from 2.0, and neither do costs; booleans are not numbers
    numbers = (int, float)
    if isinstance(a, numbers) and isinstance(b, numbers):
        if isinstance(a, bool) or isinstance(b, bool):
            return a is b
        return float(a) == float(b)
    return bool(a == b) and type(a) is type(b)
