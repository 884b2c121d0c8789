"""The scenarios of `helm-cli demo`: helm-cli commands over the shipped example files.

A step names example files by their path below the examples root (:class:`Example`), so one
scenario runs the same from a wheel, an editable install or a checkout. Each step states the
exit code it must end with: a shipped example that no longer behaves as documented is a bug.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Example:
    path: str  # below the examples root, e.g. "domains/grocery.pddl"


Arg = str | Example


@dataclass(frozen=True)
class Step:
    say: str  # what the step shows, one line
    args: tuple[Arg, ...]  # helm-cli's arguments
    expect: int  # the exit code it must end with


@dataclass(frozen=True)
class Scenario:
    name: str
    title: str
    steps: tuple[Step, ...]


def _task(name: str) -> tuple[Example, Example]:
    return Example(f"domains/{name}.pddl"), Example(f"problems/{name}.pddl")


def _explain(name: str, foils: tuple[str, ...], *extra: str) -> tuple[Arg, ...]:
    return (
        "explain",
        *_task(name),
        *(Example(f"foils/{foil}.plan") for foil in foils),
        "--plan",
        Example(f"plans/{name}.plan"),
        "--lattice",
        Example(f"domains/{name}-levels.toml"),
        *extra,
    )


ROVER = Scenario(
    "rover",
    "the paper's Example 1: a rover must recharge at the lander before it samples a rock",
    (
        Step(
            "the robot's plan is valid; the user's foil is not (exit 1: a plan is invalid)",
            (
                "validate",
                *_task("rover-battery"),
                Example("plans/rover-battery.plan"),
                Example("foils/rover-battery-direct.plan"),
            ),
            1,
        ),
        Step(
            "why not drive straight to the rock? explained to the most abstract consistent level",
            _explain("rover-battery", ("rover-battery-direct",)),
            0,
        ),
    ),
)

_GROCERY_FOILS = ("grocery-finish-alone", "grocery-lid-grasp", "grocery-low-grasp")

GROCERY = Scenario(
    "grocery",
    "the paper's robot demonstration: grocery put-away with grasps and trajectories; "
    "the robot hands the sugar jar to the human",
    (
        Step(
            "the robot's plan is valid; each level's foil fails in the robot's model (exit 1)",
            (
                "validate",
                *_task("grocery"),
                Example("plans/grocery.plan"),
                *(Example(f"foils/{foil}.plan") for foil in _GROCERY_FOILS),
            ),
            1,
        ),
        Step(
            "the naive user: why not put the jar on the shelf yourself?",
            _explain("grocery", ("grocery-finish-alone",), "--user", "naive"),
            0,
        ),
        Step(
            "the operator: why not hold the jar by its lid?",
            _explain("grocery", ("grocery-lid-grasp",), "--user", "operator"),
            0,
        ),
        Step(
            "the designer: why not grasp it low and follow these trajectories?",
            _explain("grocery", ("grocery-low-grasp",), "--user", "designer"),
            0,
        ),
        Step(
            "all three foils, from a user whose level is unknown: explained to 𝕄_min",
            _explain("grocery", _GROCERY_FOILS),
            0,
        ),
    ),
)

SCENARIOS: dict[str, Scenario] = {scenario.name: scenario for scenario in (ROVER, GROCERY)}
