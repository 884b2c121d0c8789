"""What every foil generator shares: its inputs, and the candidates it proposes.

A generator is a function from a :class:`FoilContext` to a finite, seeded stream of
:class:`Candidate` plans. It does not decide what a foil is: :mod:`.generate` checks every
candidate with the exact checker (invalid in the robot's model, valid in the chosen node), so a
generator only has to be cheap, deterministic for its ``random.Random`` and bounded.
"""

from __future__ import annotations

import random
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field

from helm_cli.compiling.compiled import CompiledTask, GroundAction


@dataclass(frozen=True)
class PlannerOptions:
    """How the abstract-plan generator calls the planner. Abstract projections can be hard for
    lama-first (sokoban's run out of any budget), so each run gets a short time limit; a run
    that hits it makes the result depend on the machine's speed, which is why runs are counted.
    """

    planner: str = "fast-downward"
    timeout: float | None = 5.0


@dataclass
class PlannerRuns:
    """Planner runs by status, filled in by the generator (mutable: the stream's side record)."""

    counts: dict[str, int] = field(default_factory=dict)

    def add(self, status: str) -> None:
        self.counts[status] = self.counts.get(status, 0) + 1


@dataclass(frozen=True)
class FoilContext:
    compiled: CompiledTask
    robot: tuple[GroundAction, ...]  # empty when the generator does not need the robot's plan
    robot_name: str
    node: int  # Λ: the model every foil must be valid in
    node_label: str
    n: int  # how many foils are wanted: generators scale their budget with it
    planner: PlannerOptions
    runs: PlannerRuns = field(default_factory=PlannerRuns, compare=False)


@dataclass(frozen=True)
class Candidate:
    actions: tuple[GroundAction, ...]
    generator: str  # the registry name of the generator that made it
    operation: str  # e.g. "drop-step", or "plan" for an abstract plan
    node: int  # the node it was made in: the target node, or the node planned in
    source: str  # how it was made, in terms of the source's steps


Generator = Callable[[FoilContext, random.Random], Iterator[Candidate]]


def steps_key(actions: tuple[GroundAction, ...]) -> tuple[tuple[str, tuple[str, ...]], ...]:
    """Identity of a plan by its step texts (hashing GroundActions would hash their schemas)."""
    return tuple((a.name, a.args) for a in actions)
