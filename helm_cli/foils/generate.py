"""Foil generation: seeded candidates from a generator, each checked exactly, the first N kept.

A foil is kept when it is **invalid in the robot's model** (nothing else would need explaining)
and **valid in the chosen node** ``Λ`` (a user holding that model could have proposed it), both
under the checker's semantics; the abstract side is decided by
:class:`~helm_cli.semantics.abstract.AbstractChecker`, and an undecided check is a rejection, not
a guess. Same inputs and seed give the same foils in the same order: every random choice comes
from ``random.Random`` seeded with a string (hashed with SHA-512, not ``hash()``), and nothing is
drawn from a set or dict without sorting.
"""

from __future__ import annotations

import random
import time
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from enum import Enum
from pathlib import Path

from helm_cli.compiling.compiled import CompiledTask, GroundAction, compile_plan
from helm_cli.errors import OptionError
from helm_cli.foils.abstract_plan import abstract_plans
from helm_cli.foils.candidates import (
    Candidate,
    FoilContext,
    Generator,
    PlannerOptions,
    PlannerRuns,
    steps_key,
)
from helm_cli.foils.mixed import interleave
from helm_cli.foils.perturb import perturb
from helm_cli.loading.plans import Plan
from helm_cli.semantics.abstract import AbstractChecker, Verdict
from helm_cli.semantics.validation import is_valid, validate


def _mixed(context: FoilContext, rng: random.Random) -> Iterator[Candidate]:
    return interleave(
        perturb(context, random.Random(f"{rng.random()}:perturb")),
        abstract_plans(context, random.Random(f"{rng.random()}:abstract-plan")),
    )


GENERATORS: dict[str, Generator] = {
    "perturb": perturb,
    "abstract-plan": abstract_plans,
    "mixed": _mixed,
}
NEEDS_ROBOT_PLAN = frozenset({"perturb", "mixed"})


class GenerationStatus(Enum):
    COMPLETE = "complete"  # N foils found
    SHORT = "short"  # the generator's candidates ran out first


@dataclass(frozen=True)
class GeneratedFoil:
    index: int  # 1-based
    steps: tuple[str, ...]  # "(name arg ...)", as helm-cli's plan reader reads them
    header: tuple[str, ...]  # ";" comment lines: how it was made
    generator: str
    operation: str
    source: str
    node: int  # where it was made (the planning node for abstract plans)
    concrete_reason: str  # why the robot's model refutes it
    actions: tuple[GroundAction, ...]

    def text(self) -> str:
        return "".join(line + "\n" for line in (*self.header, *self.steps))


@dataclass(frozen=True)
class FoilGeneration:
    foils: tuple[GeneratedFoil, ...]
    requested: int
    generator: str
    seed: int
    node: int
    node_label: str
    tried: int  # distinct candidates checked
    duplicates: int  # candidates equal to an earlier one (or to the robot's plan)
    valid_in_concrete: int
    invalid_at_node: int
    undecided: int
    seconds: float
    planner_runs: tuple[tuple[str, int], ...] = ()  # (status, count), sorted: abstract plans

    @property
    def planner_timeouts(self) -> int:
        return dict(self.planner_runs).get("timeout", 0)

    @property
    def kept(self) -> int:
        return len(self.foils)

    @property
    def status(self) -> GenerationStatus:
        return GenerationStatus.COMPLETE if self.kept >= self.requested else GenerationStatus.SHORT


def _robot_actions(
    compiled: CompiledTask, robot_plan: Plan | Sequence[GroundAction] | None, name: str
) -> tuple[tuple[GroundAction, ...], str]:
    if robot_plan is None:
        return (), name
    if isinstance(robot_plan, Plan):
        return compile_plan(compiled, robot_plan), name or robot_plan.file
    return tuple(robot_plan), name or "given plan"


def generate_foils(
    compiled: CompiledTask,
    robot_plan: Plan | Sequence[GroundAction] | None,
    checker: AbstractChecker,
    node: int,
    n: int,
    seed: int,
    generator: str = "perturb",
    *,
    node_label: str = "",
    robot_name: str = "",
    planner: PlannerOptions | None = None,
    max_candidates: int | None = None,
) -> FoilGeneration:
    """Up to ``n`` distinct foils for the model ``node`` (a Λ bitmask), reproducibly from ``seed``.

    ``robot_plan`` (a read :class:`Plan` or compiled actions) is what ``perturb`` and ``mixed``
    perturb; it must be valid in the robot's model; ``robot_name`` is how the headers name it
    (default: the plan's file). ``node_label`` names the node (default: its set of predicates).
    ``max_candidates`` caps how many candidates
    are drawn (the generators bound themselves too: ``perturb`` at 25 per wanted foil).
    """
    started = time.monotonic()
    make = GENERATORS.get(generator)
    if make is None:
        raise OptionError(
            f"unknown foil generator '{generator}'", None, f"choose one of: {', '.join(GENERATORS)}"
        )
    if n < 1:
        raise OptionError(f"the number of foils must be at least 1, got {n}", None, "e.g. -n 4")
    robot, robot_name = _robot_actions(compiled, robot_plan, robot_name)
    if generator in NEEDS_ROBOT_PLAN:
        if not robot:
            raise OptionError(
                f"the '{generator}' generator needs the robot's plan (a non-empty one)",
                None,
                "pass --plan PLAN, or install the planners so that helm-cli can make it",
            )
        if not is_valid(compiled, robot, checker.semantics):
            reason = validate(compiled, robot, checker.semantics).reason()
            raise OptionError(
                f"the robot's plan {robot_name} is invalid: {reason}",
                None,
                "foils are perturbations of a valid plan; check the plan with helm-cli validate",
            )
    label = node_label or "{" + ", ".join(compiled.predicate_names(node)) + "}"
    runs = PlannerRuns()
    options = planner or PlannerOptions()
    context = FoilContext(compiled, robot, robot_name, node, label, n, options, runs)
    rng = random.Random(f"helm-cli foils:{seed}:{generator}")
    seen = {steps_key(robot)}
    kept: list[tuple[Candidate, str]] = []
    tried = duplicates = valid_concrete = invalid_node = undecided = drawn = 0
    stream = make(context, rng)
    for candidate in stream:
        drawn += 1
        if max_candidates is not None and drawn > max_candidates:
            break
        key = steps_key(candidate.actions)
        if not candidate.actions or key in seen:
            duplicates += 1
            continue
        seen.add(key)
        tried += 1
        if is_valid(compiled, candidate.actions, checker.semantics):
            valid_concrete += 1
            continue
        verdict = checker.check(candidate.actions, node).verdict
        if verdict is Verdict.UNDECIDED:
            undecided += 1
            continue
        if verdict is Verdict.INVALID:
            invalid_node += 1
            continue
        reason = validate(compiled, candidate.actions, checker.semantics).reason()
        kept.append((candidate, reason))
        if len(kept) == n:
            break
    close = getattr(stream, "close", None)
    if close is not None:
        close()  # the abstract-plan generator removes its temporary folder
    foils = tuple(
        _foil(index, candidate, reason, context, seed, checker, n)
        for index, (candidate, reason) in enumerate(kept, start=1)
    )
    return FoilGeneration(
        foils=foils,
        requested=n,
        generator=generator,
        seed=seed,
        node=node,
        node_label=label,
        tried=tried,
        duplicates=duplicates,
        valid_in_concrete=valid_concrete,
        invalid_at_node=invalid_node,
        undecided=undecided,
        seconds=time.monotonic() - started,
        planner_runs=tuple(sorted(runs.counts.items())),
    )


def _foil(
    index: int,
    candidate: Candidate,
    reason: str,
    context: FoilContext,
    seed: int,
    checker: AbstractChecker,
    n: int,
) -> GeneratedFoil:
    names = context.compiled.predicate_names
    made_in = "{" + ", ".join(names(candidate.node)) + "}"
    header = [
        f"; foil {index} of {n}, made by helm-cli foils",
        f"; generator: {candidate.generator} ({candidate.operation}), seed {seed}",
        f"; valid in node {_node_text(context.node_label, names(context.node))}",
        f"; made in node {made_in}" if candidate.node != context.node else "",
        f"; source: {candidate.source}",
        f"; invalid in the robot's model ({checker.semantics.value} semantics): {reason}",
    ]
    return GeneratedFoil(
        index=index,
        steps=tuple(a.text() for a in candidate.actions),
        header=tuple(line for line in header if line),
        generator=candidate.generator,
        operation=candidate.operation,
        source=candidate.source,
        node=candidate.node,
        concrete_reason=reason,
        actions=candidate.actions,
    )


def _node_text(label: str, unknown: tuple[str, ...]) -> str:
    """``top (unknown: a, b)``, or just ``{a, b}`` when the label is the set itself."""
    if label.startswith("{"):
        return label
    return f"{label} (unknown: {', '.join(unknown) or 'nothing'})"


def foil_file_name(index: int) -> str:
    return f"foil-{index:03d}.plan"


def write_foils(generation: FoilGeneration, out_dir: str | Path) -> list[Path]:
    """``foil-001.plan`` ... in ``out_dir`` (created); other files there are left alone."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for foil in generation.foils:
        path = out / foil_file_name(foil.index)
        path.write_text(foil.text(), encoding="utf-8")
        paths.append(path)
    return paths
