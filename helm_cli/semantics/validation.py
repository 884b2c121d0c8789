"""Plan validation in the concrete model, with the detail VAL users expect.

Two entry points: :func:`is_valid` is the hot loop (a handful of int operations per step) used by
everything that checks many plans; :func:`validate` replays the plan once more to say why a plan
fails: the first step whose precondition fails, every step that became a no-op under ``noop``,
and the goal literals not reached.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from enum import Enum

from helm_cli.compiling.compiled import CompiledTask, GroundAction
from helm_cli.compiling.formulas import failed_parts
from helm_cli.loading.task import literal_text
from helm_cli.semantics import Semantics as Semantics  # re-exported: its home before


class PlanStatus(Enum):
    VALID = "valid"
    INVALID = "invalid"


@dataclass(frozen=True)
class StepFailure:
    """A step whose precondition does not hold: 1-based index, ground action, unmet literals."""

    step: int
    action: str
    unmet: tuple[str, ...]

    def describe(self) -> str:
        return f"step {self.step} {self.action}: precondition {', '.join(self.unmet)} does not hold"


@dataclass(frozen=True)
class ValidationResult:
    plan: str
    semantics: Semantics
    status: PlanStatus
    length: int
    cost: float
    first_failure: StepFailure | None
    noop_steps: tuple[StepFailure, ...]
    unmet_goals: tuple[str, ...]
    declared_cost: float | None = None

    @property
    def valid(self) -> bool:
        return self.status is PlanStatus.VALID

    def reason(self) -> str:
        """One line saying why the plan fails (empty when it is valid)."""
        if self.valid:
            return ""
        if self.semantics is Semantics.STRICT and self.first_failure is not None:
            return self.first_failure.describe()
        parts = []
        if self.unmet_goals:
            parts.append(f"goal {', '.join(self.unmet_goals)} not reached")
        if self.first_failure is not None:
            parts.append(f"first no-op: {self.first_failure.describe()}")
        return "; ".join(parts)


def is_valid(compiled: CompiledTask, actions: Sequence[GroundAction], semantics: Semantics) -> bool:
    if compiled.adl:
        return _is_valid_adl(compiled, actions, semantics)
    state = compiled.init
    strict = semantics is Semantics.STRICT
    for a in actions:
        if a.equalities_hold and state & a.pre_pos == a.pre_pos and not state & a.pre_neg:
            state = (state & a.keep) | a.add
        elif strict:
            return False
    return state & compiled.goal_pos == compiled.goal_pos and not state & compiled.goal_neg


def _is_valid_adl(
    compiled: CompiledTask, actions: Sequence[GroundAction], semantics: Semantics
) -> bool:
    """The ADL loop: only ADL tasks pay for formula evaluation (STRIPS keeps the loop above)."""
    state = compiled.init
    strict = semantics is Semantics.STRICT
    for a in actions:
        if a.applicable(state):
            state = a.progress(state)
        elif strict:
            return False
    return compiled.goal_holds(state)


def _failure(compiled: CompiledTask, index: int, action: GroundAction, state: int) -> StepFailure:
    unmet = [literal_text(atom, positive) for atom, positive in compiled.unmet(action, state)]
    unmet += compiled.unmet_equalities(action)
    if action.condition is not None:
        unmet += failed_parts(action.condition, state, compiled.atom_text)
    return StepFailure(index, action.text(), tuple(unmet))


def validate(
    compiled: CompiledTask,
    actions: Sequence[GroundAction],
    semantics: Semantics,
    plan_name: str = "",
    declared_cost: float | None = None,
) -> ValidationResult:
    state = compiled.init
    noops: list[StepFailure] = []
    cost = sum([a.cost for a in actions])  # the plan as written, even where it fails
    adl = compiled.adl
    for index, action in enumerate(actions, start=1):
        if adl:
            if action.applicable(state):
                state = action.progress(state)
                continue
        elif (  # GroundAction.applicable, inlined: this loop is most of validating a plan
            action.equalities_hold
            and state & action.pre_pos == action.pre_pos
            and not state & action.pre_neg
        ):
            state = (state & action.keep) | action.add  # STRIPS: masks only
            continue
        noops.append(_failure(compiled, index, action, state))
        if semantics is Semantics.STRICT:
            break
    unmet_goals: tuple[str, ...] = ()
    if not (noops and semantics is Semantics.STRICT):
        missing = compiled.atoms_in(compiled.goal_pos & ~state)
        present = compiled.atoms_in(compiled.goal_neg & state)
        unmet_goals = tuple(
            [literal_text(a, True) for a in missing] + [literal_text(a, False) for a in present]
        )
        if compiled.goal_condition is not None:
            unmet_goals += tuple(failed_parts(compiled.goal_condition, state, compiled.atom_text))
    failed = bool(unmet_goals) or (semantics is Semantics.STRICT and bool(noops))
    return ValidationResult(
        plan=plan_name,
        semantics=semantics,
        status=PlanStatus.INVALID if failed else PlanStatus.VALID,
        length=len(actions),
        cost=cost,
        first_failure=noops[0] if noops else None,
        noop_steps=tuple(noops) if semantics is Semantics.NOOP else (),
        unmet_goals=unmet_goals,
        declared_cost=declared_cost,
    )
