"""`helm-cli validate` results as text and JSON."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from rich.text import Text

from helm_cli.render import number
from helm_cli.semantics.validation import StepFailure, ValidationResult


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


def validation_text(result: ValidationResult) -> Text:
    text = Text()
    text.append(f"{result.plan}: ")
    if result.valid:
        text.append("valid", style="bold green")
    else:
        text.append("INVALID", style="bold red")
    text.append(
        f" under {result.semantics.value} semantics ({result.length} steps, "
        f"cost {number(result.cost)})"
    )
    if result.declared_cost is not None and number(result.declared_cost) != number(result.cost):
        text.append(f" [plan file claims cost {number(result.declared_cost)}]", style="yellow")
    text.append("\n")
    if result.semantics.value == "strict" and result.first_failure is not None:
        f = result.first_failure
        text.append(f"  step {f.step} {f.action} fails: unmet precondition ", style="red")
        text.append(", ".join(f.unmet) + "\n")
    for f in result.noop_steps:
        text.append(f"  step {f.step} {f.action} is a no-op: unmet precondition ", style="yellow")
        text.append(", ".join(f.unmet) + "\n")
    for goal in result.unmet_goals:
        text.append("  goal not reached: ", style="red")
        text.append(goal + "\n")
    return text
