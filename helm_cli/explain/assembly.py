"""An explanation as the user is told it: model updates, and why each foil now fails."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from helm_cli.abstraction.consistency import Foil
from helm_cli.abstraction.lattice import Lattice
from helm_cli.compiling.compiled import CompiledTask
from helm_cli.costs import ModelUpdate, model_updates
from helm_cli.search.problem import Explanation
from helm_cli.semantics.abstract import AbstractChecker, Verdict


@dataclass(frozen=True)
class FoilFailure:
    """Why a foil fails for the user at ``model`` once the explanation is revealed."""

    foil: str
    model: str
    verdict: Verdict
    blocked_steps: tuple[str, ...]
    unreachable_goals: tuple[str, ...]
    reason: str


@dataclass(frozen=True)
class ExplainedSet:
    explanation: Explanation
    updates: tuple[ModelUpdate, ...]
    failures: tuple[FoilFailure, ...]


def assemble(
    compiled: CompiledTask,
    checker: AbstractChecker,
    foils: Sequence[Foil],
    models: Sequence[int],
    lattice: Lattice,
    explanation: Explanation,
) -> ExplainedSet:
    updates = tuple(u for p in explanation.predicates for u in model_updates(compiled.task, p))
    failures = []
    for model in models:
        reached = model & ~explanation.mask
        for foil in foils:
            check = checker.check(foil.actions, reached)  # independent re-check of the claim
            blocked, goals = checker.why_invalid(foil.actions, reached, explanation.mask & model)
            failures.append(
                FoilFailure(
                    foil=foil.name,
                    model=lattice.name_of(model, compiled),
                    verdict=check.verdict,
                    blocked_steps=tuple(blocked),
                    unreachable_goals=tuple(goals),
                    reason=check.reason,
                )
            )
    return ExplainedSet(explanation, updates, tuple(failures))
