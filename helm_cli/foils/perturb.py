"""Foils by perturbing the robot's plan: drop a step, drop a block, swap two steps, move one.

These are the user's "why not just skip that?" and "why not do this first?" questions. Each
operation draws its positions from the seeded ``random.Random``; the stream is bounded (25 draws
per wanted foil, at least 100), and a perturbation that changes nothing is not proposed.
"""

from __future__ import annotations

import random
from collections.abc import Callable, Iterator

from helm_cli.compiling.compiled import GroundAction
from helm_cli.foils.candidates import Candidate, FoilContext

Steps = tuple[GroundAction, ...]
Perturbation = tuple[Steps, str]

DRAWS_PER_FOIL = 25
MIN_DRAWS = 100


def _drop_step(plan: Steps, rng: random.Random) -> Perturbation | None:
    if len(plan) < 2:
        return None
    i = rng.randrange(len(plan))
    return plan[:i] + plan[i + 1 :], f"dropped step {i + 1} {plan[i].text()}"


def _drop_block(plan: Steps, rng: random.Random) -> Perturbation | None:
    if len(plan) < 3:
        return None
    size = rng.randint(2, max(2, len(plan) // 2))
    i = rng.randrange(len(plan) - size + 1)
    return plan[:i] + plan[i + size :], f"dropped steps {i + 1}-{i + size}"


def _swap_steps(plan: Steps, rng: random.Random) -> Perturbation | None:
    if len(plan) < 2:
        return None
    i, j = sorted(rng.sample(range(len(plan)), 2))
    if plan[i] is plan[j]:
        return None
    swapped = (*plan[:i], plan[j], *plan[i + 1 : j], plan[i], *plan[j + 1 :])
    return swapped, f"swapped steps {i + 1} {plan[i].text()} and {j + 1} {plan[j].text()}"


def _move_step(plan: Steps, rng: random.Random) -> Perturbation | None:
    if len(plan) < 2:
        return None
    i = rng.randrange(len(plan))
    rest = plan[:i] + plan[i + 1 :]
    j = rng.randrange(len(rest) + 1)
    if j == i:
        return None
    moved = (*rest[:j], plan[i], *rest[j:])
    return moved, f"moved step {i + 1} {plan[i].text()} to position {j + 1}"


OPERATIONS: dict[str, Callable[[Steps, random.Random], Perturbation | None]] = {
    "drop-step": _drop_step,
    "drop-block": _drop_block,
    "swap-steps": _swap_steps,
    "move-step": _move_step,
}


def perturb(context: FoilContext, rng: random.Random) -> Iterator[Candidate]:
    names = sorted(OPERATIONS)
    where = f"robot plan {context.robot_name} ({len(context.robot)} steps)"
    for _ in range(max(MIN_DRAWS, DRAWS_PER_FOIL * context.n)):
        name = rng.choice(names)
        made = OPERATIONS[name](context.robot, rng)
        if made is None:
            continue
        actions, how = made
        yield Candidate(actions, "perturb", name, context.node, f"{where}: {how}")
