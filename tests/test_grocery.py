"""The grocery put-away example (the paper's robot demonstration): the designed explanations.

The example is designed so that each expertise level of ``domains/grocery-levels.toml`` gets a
different cheapest explanation for the foil it would propose (see the files' comments):

- naive (knows no geometry), "put the jar on the shelf yourself": the top grasp the robot holds
  the jar with is no put-down pose, ``{is_putdown_pose}`` (cost 3: three place actions);
- operator (knows put-down poses), "hold it by the lid": the lid is no pick-up pose,
  ``{is_pickup_pose}`` (cost 1);
- designer (knows every pose), "grasp it low, along these trajectories": lifting from the bottom
  collides with the table, ``{is_collision_free_traj}`` (cost 4).

A level that already knows why a foil fails cannot have proposed it: the foil is excluded for that
level (exit 1, nothing to explain). :data:`DESIGNED` is that table, written by hand. It is checked
twice, independently: against a brute force here (every subset of ℙ, validity by plain belief
tracking, costs counted on the domain as parsed by the `pddl` library, 𝕄_min from the TOML
file), and against `helm-cli explain` for every method, in text and JSON.
"""

from __future__ import annotations

import heapq
import json
import tomllib
from collections.abc import Iterator
from itertools import combinations
from pathlib import Path
from typing import Any

import pddl
import pytest
from click.testing import CliRunner, Result
from pddl.logic.base import And, Not
from pddl.logic.predicates import Predicate

from helm_cli.cli.main import cli
from helm_cli.compiling.compiled import CompiledTask, GroundAction, compile_plan
from helm_cli.compiling.grounding import ground_all
from helm_cli.loading.load import load_task
from helm_cli.loading.plans import read_plan
from helm_cli.semantics.abstract import AbstractChecker, Verdict
from helm_cli.semantics.beliefs import belief_check
from helm_cli.semantics.validation import Semantics, is_valid

REPO = Path(__file__).resolve().parent.parent
DOMAIN = REPO / "domains" / "grocery.pddl"
PROBLEM = REPO / "problems" / "grocery.pddl"
PLAN = REPO / "plans" / "grocery.plan"
LEVELS = REPO / "domains" / "grocery-levels.toml"
METHODS = ("ihs", "astar", "blind", "greedy")
FOILS = ("grocery-finish-alone", "grocery-lid-grasp", "grocery-low-grasp")
LEVEL_NAMES = ("naive", "operator", "designer")
OWN_FOIL = {
    "naive": "grocery-finish-alone",
    "operator": "grocery-lid-grasp",
    "designer": "grocery-low-grasp",
}
# the designed answer: (foil, level) -> the one cheapest explanation, or None: excluded
DESIGNED: dict[tuple[str, str], frozenset[str] | None] = {
    ("grocery-finish-alone", "naive"): frozenset({"is_putdown_pose"}),
    ("grocery-finish-alone", "operator"): None,
    ("grocery-finish-alone", "designer"): None,
    ("grocery-lid-grasp", "naive"): frozenset({"is_pickup_pose"}),
    ("grocery-lid-grasp", "operator"): frozenset({"is_pickup_pose"}),
    ("grocery-lid-grasp", "designer"): None,
    ("grocery-low-grasp", "naive"): frozenset({"is_collision_free_traj"}),
    ("grocery-low-grasp", "operator"): frozenset({"is_collision_free_traj"}),
    ("grocery-low-grasp", "designer"): frozenset({"is_collision_free_traj"}),
}
DESIGNED_COSTS = {"is_pickup_pose": 1, "is_putdown_pose": 3, "is_collision_free_traj": 4}


def foil_path(name: str) -> Path:
    return REPO / "foils" / f"{name}.plan"


# the independent reference ------------------------------------------------------------------------


def _literals(formula: Any) -> Iterator[tuple[str, str]]:
    """(predicate, literal text) of a conjunction of literals as `pddl` parsed it."""
    parts = formula.operands if isinstance(formula, And) else (formula,)
    for part in parts:
        atom = part.argument if isinstance(part, Not) else part
        if isinstance(atom, Predicate):
            yield str(atom.name), str(part)


def reference_costs() -> dict[str, int]:
    """SEMANTICS.md §4 counted on the `pddl` AST: distinct literals per action and group, goal."""
    domain, problem = pddl.parse_domain(DOMAIN), pddl.parse_problem(PROBLEM)
    costs: dict[str, int] = {}
    groups: list[set[tuple[str, str]]] = []
    for action in domain.actions:
        groups.append(set(_literals(action.precondition)))
        effects = list(_literals(action.effect))
        groups.append({e for e in effects if not e[1].startswith("(not")})
        groups.append({e for e in effects if e[1].startswith("(not")})
    groups += [{literal} for literal in _literals(problem.goal)]
    for group in groups:
        for predicate, _ in group:
            costs[predicate] = costs.get(predicate, 0) + 1
    return costs


def read_levels() -> dict[str, frozenset[str]]:
    table = tomllib.loads(LEVELS.read_text())["levels"]
    return {name: frozenset(body["unknown"]) for name, body in table.items()}


class Reference:
    """Validity by belief tracking, explanations by enumerating every subset."""

    def __init__(self, semantics: Semantics) -> None:
        self.compiled = CompiledTask(load_task(DOMAIN, PROBLEM))
        self.checker = AbstractChecker(self.compiled, semantics)
        self.costs = reference_costs()

    def actions(self, foil: str) -> tuple[GroundAction, ...]:
        return compile_plan(self.compiled, read_plan(foil_path(foil)))

    def valid(self, foil: str, unknown: frozenset[str]) -> bool:
        lam = self.compiled.predicate_mask(unknown)
        verdict = belief_check(self.checker, self.actions(foil), lam).verdict
        assert verdict is not Verdict.UNDECIDED
        return verdict is Verdict.VALID

    def minimal_abstraction_set(
        self, foils: tuple[str, ...], levels: dict[str, frozenset[str]]
    ) -> list[str]:
        consistent = [n for n, u in levels.items() if all(self.valid(f, u) for f in foils)]
        return [n for n in consistent if not any(levels[n] < levels[m] for m in consistent)]

    def optima(
        self, foils: tuple[str, ...], models: list[frozenset[str]]
    ) -> tuple[float, list[frozenset[str]]]:
        space = sorted(frozenset().union(*models))
        best: tuple[float, list[frozenset[str]]] = (float("inf"), [])
        for size in range(len(space) + 1):
            for chosen in combinations(space, size):
                reveal = frozenset(chosen)
                if any(self.valid(f, m - reveal) for f in foils for m in models):
                    continue
                cost = sum(self.costs[p] for p in reveal)
                if cost < best[0]:
                    best = (cost, [reveal])
                elif cost == best[0]:
                    best[1].append(reveal)
        return best


@pytest.fixture(scope="module", params=list(Semantics), ids=lambda s: s.value)
def reference(request: pytest.FixtureRequest) -> Reference:
    return Reference(request.param)


def test_reference_costs_are_the_designed_ones() -> None:
    costs = reference_costs()
    assert {p: costs[p] for p in DESIGNED_COSTS} == DESIGNED_COSTS


@pytest.mark.parametrize(("foil", "level"), list(DESIGNED))
def test_brute_force_agrees_with_the_designed_table(
    reference: Reference, foil: str, level: str
) -> None:
    unknown = read_levels()[level]
    assert not reference.valid(foil, frozenset())  # every foil fails for the robot
    designed = DESIGNED[(foil, level)]
    if designed is None:
        assert not reference.valid(foil, unknown)  # the level already knows why it fails
        return
    assert reference.valid(foil, unknown)
    cost, optima = reference.optima((foil,), [unknown])
    assert optima == [designed]  # the one cheapest explanation
    assert cost == sum(DESIGNED_COSTS[p] for p in designed)


def test_brute_force_all_foils_without_a_level(reference: Reference) -> None:
    levels = read_levels()
    assert reference.minimal_abstraction_set(FOILS, levels) == ["naive"]
    cost, optima = reference.optima(FOILS, [levels["naive"]])
    assert optima == [frozenset(DESIGNED_COSTS)] and cost == 8


def test_each_level_gets_a_different_explanation_for_its_own_foil() -> None:
    own = [DESIGNED[(foil, level)] for level, foil in OWN_FOIL.items()]
    assert None not in own
    assert len(set(own)) == len(own)


# the example itself -------------------------------------------------------------------------------


def _cheapest_plan(compiled: CompiledTask, allowed: set[str]) -> float | None:
    """Uniform-cost search over the concrete state space (small: three items)."""
    actions = [a for a in ground_all(compiled).actions if a.name in allowed]
    dist = {compiled.init: 0.0}
    queue = [(0.0, compiled.init)]
    while queue:
        d, state = heapq.heappop(queue)
        if d > dist[state]:
            continue
        if state & compiled.goal_pos == compiled.goal_pos:
            return d
        for action in actions:
            if action.applicable(state):
                nxt = (state & action.keep) | action.add
                if d + action.cost < dist.get(nxt, float("inf")):
                    dist[nxt] = d + action.cost
                    heapq.heappush(queue, (d + action.cost, nxt))
    return None


def test_the_robot_cannot_shelve_the_sugar_itself_and_its_plan_is_optimal() -> None:
    compiled = CompiledTask(load_task(DOMAIN, PROBLEM))
    names = set(compiled.task.domain.actions)
    assert _cheapest_plan(compiled, names - {"handover"}) is None
    plan = read_plan(PLAN)
    actions = compile_plan(compiled, plan)
    assert is_valid(compiled, actions, Semantics.STRICT)
    assert [a.name for a in actions].count("handover") == 1
    assert _cheapest_plan(compiled, names) == sum(a.cost for a in actions) == plan.declared_cost


def test_the_lattice_is_a_chain_of_the_geometric_predicates() -> None:
    levels = read_levels()
    assert set(levels) == set(LEVEL_NAMES)
    assert levels["designer"] < levels["operator"] < levels["naive"] == frozenset(DESIGNED_COSTS)


# helm-cli explain ---------------------------------------------------------------------------------


def explain(*args: str) -> Result:
    return CliRunner().invoke(
        cli,
        [
            "explain",
            str(DOMAIN),
            str(PROBLEM),
            *args,
            "--plan",
            str(PLAN),
            "--lattice",
            str(LEVELS),
        ],
    )


CASES = [(foil, level, method) for (foil, level) in DESIGNED for method in METHODS]


@pytest.mark.parametrize(("foil", "level", "method"), CASES)
def test_explain_json_per_level(foil: str, level: str, method: str) -> None:
    result = explain(str(foil_path(foil)), "--user", level, "--method", method, "--json")
    designed = DESIGNED[(foil, level)]
    doc = json.loads(result.stdout)
    if designed is None:
        assert result.exit_code == 1, result.output
        assert doc["minimal_abstraction_set"] == []
        assert doc["explanations"] == []
        assert [(f["foil"], f["status"]) for f in doc["excluded_foils"]] == [
            (str(foil_path(foil)), "invalid-for-user")  # that level already sees it fail
        ]
        return
    assert result.exit_code == 0, result.output
    unknown = sorted(read_levels()[level], key=list(DESIGNED_COSTS).index)
    assert doc["minimal_abstraction_set"] == [{"name": level, "unknown": unknown}]
    assert doc["excluded_foils"] == []
    [found] = doc["explanations"]
    assert set(found["predicates"]) == designed
    assert found["cost"] == sum(DESIGNED_COSTS[p] for p in designed)
    assert [(f["foil"], f["model"], f["verdict"]) for f in found["foils"]] == [
        (str(foil_path(foil)), level, "invalid")
    ]
    assert doc["optimal"] is (method != "greedy")


@pytest.mark.parametrize(("foil", "level", "method"), CASES)
def test_explain_text_per_level(foil: str, level: str, method: str) -> None:
    result = explain(str(foil_path(foil)), "--user", level, "--method", method)
    designed = DESIGNED[(foil, level)]
    out = result.stdout
    if designed is None:
        assert result.exit_code == 1, result.output
        assert (
            f"excluded foil {foil_path(foil)}: invalid-for-user: already fails for {level}" in out
        )
        assert "explanation 1" not in out
        return
    assert result.exit_code == 0, result.output
    [predicate] = designed
    cost = DESIGNED_COSTS[predicate]
    assert f"explanation 1: reveal {predicate} (cost {cost}, size 1)\n" in out
    assert f"{foil_path(foil)} now fails for {level}:" in out
    assert "explanation 2" not in out
    assert f"the user's model (--user): {level} (does not know " in out


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("foils", [(f,) for f in FOILS] + [FOILS], ids=lambda f: "+".join(f))
def test_explain_without_user_covers_the_minimal_abstraction_set(
    foils: tuple[str, ...], method: str
) -> None:
    # every foil is valid for the naive level, the top of the chain: 𝕄_min = {naive}, and the
    # foils need one predicate each (designed: each foil fails for one geometric reason)
    result = explain(*(str(foil_path(f)) for f in foils), "--method", method, "--json")
    assert result.exit_code == 0, result.output
    doc = json.loads(result.stdout)
    assert [m["name"] for m in doc["minimal_abstraction_set"]] == ["naive"]
    [found] = doc["explanations"]
    expected = frozenset().union(*(DESIGNED[(f, "naive")] or frozenset() for f in foils))
    assert set(found["predicates"]) == expected
    assert {(f["foil"], f["model"]) for f in found["foils"]} == {
        (str(foil_path(f)), "naive") for f in foils
    }
    text = explain(*(str(foil_path(f)) for f in foils), "--method", method).stdout
    assert "minimal abstraction set: naive (does not know " in text
    assert f"(cost {sum(DESIGNED_COSTS[p] for p in expected)}, size {len(expected)})" in text
