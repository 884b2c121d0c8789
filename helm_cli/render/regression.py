"""``batch --expect`` differences as readable text: one line per changed field."""

from __future__ import annotations

import json
from typing import Any

from helm_cli.regression.expected import Comparison, Difference, DifferenceKind


def _value(value: Any) -> str:
    return json.dumps(value, sort_keys=True)


def _where(difference: Difference) -> str:
    return f"line {difference.line}" + (f" ({difference.id})" if difference.id else "")


def difference_text(difference: Difference) -> str:
    where = _where(difference)
    if difference.kind is DifferenceKind.MISSING:
        return f"{where}: missing: expected, but this run has no result for it"
    if difference.kind is DifferenceKind.EXTRA:
        return f"{where}: extra: this run has a result the expected file does not"
    return (
        f"{where}: {difference.field}: expected {_value(difference.expected)}, "
        f"got {_value(difference.got)}"
    )


def comparison_text(comparison: Comparison, expected_file: str) -> str:
    if comparison.matches:
        return f"expect: all {comparison.lines} lines match {expected_file}"
    lines = [difference_text(d) for d in comparison.differences]
    lines.append(
        f"expect: {len(comparison.differences)} difference(s) in {comparison.differing_lines} "
        f"of {comparison.lines} lines against {expected_file}"
    )
    return "\n".join(lines)
