"""`helm-cli plan` results as text and JSON."""

from __future__ import annotations

from typing import Any

from helm_cli.planning.fast_downward import PlanResult
from helm_cli.planning.output import CheckedPlan
from helm_cli.render import number


def plan_json(
    domain: str,
    problem: str,
    result: PlanResult,
    checked: CheckedPlan | None,
    output: str | None,
) -> dict[str, Any]:
    return {
        "schema": "helm-cli/plan/1",
        "domain": domain,
        "problem": problem,
        "planner": result.planner,
        "configuration": result.configuration,
        "optimal": result.optimal and checked is not None,
        "status": result.status.value,
        "plan": list(result.steps) if checked is not None else None,
        "length": len(result.steps) if checked is not None else None,
        "cost": number(checked.cost) if checked is not None else None,
        "cost_kind": checked.cost_kind if checked is not None else None,
        "validated": checked is not None,
        "output": output,
        "message": result.message,
        "seconds": round(result.seconds, 3),
    }


def plan_summary(result: PlanResult, checked: CheckedPlan | None, output: str | None) -> str:
    """One line for stderr (or stdout with -o): what ran and what came out."""
    who = f"{result.planner} ({result.configuration})"
    seconds = f"{result.seconds:.2f} s"
    if checked is None:
        why = f": {result.message}" if result.message else ""
        return f"no plan: {who} ended with status {result.status.value} after {seconds}{why}"
    where = f"wrote {output}: " if output else ""
    optimal = "optimal" if result.optimal else "not proven optimal"
    return (
        f"{where}{len(result.steps)} steps, cost {number(checked.cost)} ({checked.cost_kind}); "
        f"{who}, {optimal}, valid under helm-cli's validator; {seconds}"
    )
