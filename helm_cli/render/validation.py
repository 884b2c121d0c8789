"""`helm-cli validate` results as text and JSON."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

from helm_cli.render import Segments, number, plain, styled
from helm_cli.semantics.validation import StepFailure, ValidationResult

if TYPE_CHECKING:
    from rich.text import Text


def _failure_json(failure: StepFailure | None) -> dict[str, Any] | None:
    if failure is None:
        return None
    return {"step": failure.step, "action": failure.action, "unmet": list(failure.unmet)}


def validation_json(result: ValidationResult) -> dict[str, Any]:
    return {
        "plan": result.plan,
        "valid": result.valid,
        "status": result.status.value,
        "semantics": result.semantics.value,
        "length": result.length,
        "cost": number(result.cost),
        "declared_cost": None if result.declared_cost is None else number(result.declared_cost),
        "first_failure": _failure_json(result.first_failure),
        "noop_steps": [_failure_json(f) for f in result.noop_steps],
        "unmet_goals": list(result.unmet_goals),
    }


def validations_json(results: Sequence[ValidationResult]) -> dict[str, Any]:
    return {
        "schema": "helm-cli/validate/1",
        "all_valid": all(r.valid for r in results),
        "plans": [validation_json(r) for r in results],
    }


def validation_segments(result: ValidationResult) -> Segments:
    """The text report as (text, style) pieces: rich renders them on a terminal, and the plain
    path joins them (rich prints exactly the characters to a pipe)."""
    out: Segments = [(f"{result.plan}: ", "")]
    if result.valid:
        out.append(("valid", "bold green"))
    else:
        out.append(("INVALID", "bold red"))
    out.append(
        (
            f" under {result.semantics.value} semantics ({result.length} steps, "
            f"cost {number(result.cost)})",
            "",
        )
    )
    if result.declared_cost is not None and number(result.declared_cost) != number(result.cost):
        out.append((f" [plan file claims cost {number(result.declared_cost)}]", "yellow"))
    out.append(("\n", ""))
    if result.semantics.value == "strict" and result.first_failure is not None:
        f = result.first_failure
        out.append((f"  step {f.step} {f.action} fails: unmet precondition ", "red"))
        out.append((", ".join(f.unmet) + "\n", ""))
    for f in result.noop_steps:
        out.append((f"  step {f.step} {f.action} is a no-op: unmet precondition ", "yellow"))
        out.append((", ".join(f.unmet) + "\n", ""))
    for goal in result.unmet_goals:
        out.append(("  goal not reached: ", "red"))
        out.append((goal + "\n", ""))
    return out


def validation_text(result: ValidationResult) -> Text:
    return styled(validation_segments(result))


def validation_plain(result: ValidationResult) -> str:
    """What ``console.print(validation_text(result), end="")`` writes to a pipe."""
    return plain(validation_segments(result))
