"""A planner's plan, checked by helm-cli's own validator and written in the IPC format.

The plan is replayed on the compiled task under ``strict`` semantics (PDDL/VAL) before anything
is written: a plan the planner calls valid and helm-cli does not is a disagreement between two
implementations, which is a bug to report (an internal error), not a file to hand to a user.
"""

from __future__ import annotations

from dataclasses import dataclass

from helm_cli.compiling.compiled import CompiledTask, GroundAction, compile_plan
from helm_cli.errors import HelmError
from helm_cli.loading.plans import parse_plan_text
from helm_cli.planning.fast_downward import PlanResult
from helm_cli.render import number
from helm_cli.semantics.validation import Semantics, ValidationResult, validate


class PlannerDisagreement(RuntimeError):
    """The planner's plan does not map onto the task or does not validate: a bug somewhere."""


@dataclass(frozen=True)
class CheckedPlan:
    result: PlanResult
    actions: tuple[GroundAction, ...]
    validation: ValidationResult
    cost_kind: str  # "unit cost" (no action costs: the length) or "general cost"

    @property
    def cost(self) -> float:
        return self.validation.cost

    def text(self) -> str:
        """The plan file: one step per line, then Fast Downward's cost line."""
        lines = [*self.result.steps, f"; cost = {number(self.cost)} ({self.cost_kind})"]
        return "\n".join(lines) + "\n"


def check_planner_plan(compiled: CompiledTask, result: PlanResult) -> CheckedPlan:
    """Compile and validate a solved :class:`PlanResult` on ``compiled``."""
    body = "".join(step + "\n" for step in result.steps)
    try:
        actions = compile_plan(compiled, parse_plan_text(body, f"<{result.planner} plan>"))
    except HelmError as error:
        raise PlannerDisagreement(f"the planner's plan does not fit the task: {error}") from None
    validation = validate(compiled, actions, Semantics.STRICT, f"<{result.planner} plan>")
    if not validation.valid:
        raise PlannerDisagreement(
            f"{result.planner} returned a plan that helm-cli's validator rejects: "
            f"{validation.reason()}"
        )
    kind = "general cost" if compiled.task.domain.uses_action_costs else "unit cost"
    return CheckedPlan(result, actions, validation, kind)
