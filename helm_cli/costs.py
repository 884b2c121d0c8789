"""What revealing a predicate costs: the model updates it brings (SEMANTICS.md §4).

``updates`` (default) counts, on the lifted domain, each distinct literal over the predicate in
each action schema's precondition, add effects and delete effects, plus each goal literal over it:
the paper's rovers example gives ``C(have_soil_analysis) = 2``. ``unit`` makes every predicate
cost 1 (minimises the explanation's size). A TOML or YAML file maps predicates to non-negative
costs; predicates it does not name keep their ``updates`` cost.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from enum import Enum
from pathlib import Path

from helm_cli.errors import OptionError, SourceLocation, locate
from helm_cli.loading.load import read_text
from helm_cli.loading.task import Task, formula_literals, literal_text


class UpdateKind(Enum):
    PRECONDITION = "precondition"
    NEGATIVE_PRECONDITION = "negative-precondition"
    ADD_EFFECT = "add-effect"
    DELETE_EFFECT = "delete-effect"
    GOAL = "goal"
    CONDITION = "condition"  # in an effect condition (ADL, SEMANTICS.md §7)
    NEGATIVE_CONDITION = "negative-condition"


@dataclass(frozen=True)
class ModelUpdate:
    """One fact the user learns, e.g. ``sample_soil-has-add-effect-have_soil_analysis``."""

    predicate: str
    kind: UpdateKind
    action: str | None  # None for goal updates
    literal: str
    effect: str = field(default="", compare=False)  # conditions: the effect they guard

    @property
    def name(self) -> str:
        if self.kind is UpdateKind.GOAL:
            return f"goal-has-{self.predicate}"
        if self.kind in (UpdateKind.CONDITION, UpdateKind.NEGATIVE_CONDITION):
            return f"{self.action}-has-{self.kind.value}-{self.predicate}-in-effect-{self.effect}"
        return f"{self.action}-has-{self.kind.value}-{self.predicate}"

    def sentence(self) -> str:
        if self.kind is UpdateKind.GOAL:
            return f"The goal requires {self.literal}."
        if self.kind is UpdateKind.PRECONDITION:
            return f"'{self.action}' can only happen when {self.literal} holds."
        if self.kind is UpdateKind.NEGATIVE_PRECONDITION:
            inner = self.literal.removeprefix("(not ").removesuffix(")")
            return f"'{self.action}' can only happen when {inner} is false."
        if self.kind is UpdateKind.CONDITION:
            return f"'{self.action}' has an effect ({self.effect}) only when {self.literal} holds."
        if self.kind is UpdateKind.NEGATIVE_CONDITION:
            inner = self.literal.removeprefix("(not ").removesuffix(")")
            return f"'{self.action}' has an effect ({self.effect}) only when {inner} is false."
        if self.kind is UpdateKind.ADD_EFFECT:
            return f"'{self.action}' makes {self.literal} true."
        return f"'{self.action}' makes {self.literal} false."


def model_updates(task: Task, predicate: str) -> tuple[ModelUpdate, ...]:
    """Distinct literals over ``predicate`` per group (SEMANTICS.md §4, §7): per action schema
    its precondition (formula included), its effect conditions, its add and its delete effects;
    then the goal. Literals as written; negative only directly under ``not``."""
    updates: list[ModelUpdate] = []
    for schema in task.domain.actions.values():
        pre = list(schema.pre)
        if schema.condition is not None:
            pre += formula_literals(schema.condition)
        for lit in pre:
            if lit.atom.predicate == predicate:
                kind = UpdateKind.PRECONDITION if lit.positive else UpdateKind.NEGATIVE_PRECONDITION
                updates.append(ModelUpdate(predicate, kind, schema.name, lit.text()))
        for effect in schema.effects:
            if effect.condition is None:
                continue
            guarded = "-".join(dict.fromkeys(a.predicate for a in (*effect.add, *effect.delete)))
            for lit in formula_literals(effect.condition):
                if lit.atom.predicate == predicate:
                    kind = UpdateKind.CONDITION if lit.positive else UpdateKind.NEGATIVE_CONDITION
                    updates.append(
                        ModelUpdate(predicate, kind, schema.name, lit.text(), guarded or "none")
                    )
        for kind, atoms in (
            (UpdateKind.ADD_EFFECT, schema.all_adds),
            (UpdateKind.DELETE_EFFECT, schema.all_deletes),
        ):
            for atom in atoms:
                if atom.predicate == predicate:
                    text = literal_text(atom.as_tuple(), True)
                    updates.append(ModelUpdate(predicate, kind, schema.name, text))
    for goal_atom, positive in task.problem.goal:
        if goal_atom[0] == predicate:
            goal_literal = literal_text(goal_atom, positive)
            updates.append(ModelUpdate(predicate, UpdateKind.GOAL, None, goal_literal))
    if task.problem.goal_condition is not None:
        for lit in formula_literals(task.problem.goal_condition):
            if lit.atom.predicate == predicate:
                updates.append(ModelUpdate(predicate, UpdateKind.GOAL, None, lit.text()))
    return tuple(dict.fromkeys(updates))


CostModel = Callable[[Task, Sequence[str]], dict[str, float]]


def updates_costs(task: Task, predicates: Sequence[str]) -> dict[str, float]:
    return {p: float(len(model_updates(task, p))) for p in predicates}


def unit_costs(task: Task, predicates: Sequence[str]) -> dict[str, float]:
    return dict.fromkeys(predicates, 1.0)


COST_MODELS: Mapping[str, CostModel] = {"updates": updates_costs, "unit": unit_costs}


def read_cost_file(path: str | Path, task: Task, predicates: Sequence[str]) -> dict[str, float]:
    file = str(path)
    text = read_text(path, "costs")
    data: object
    if file.endswith((".yaml", ".yml")):
        import yaml

        try:
            data = yaml.safe_load(text)
        except yaml.YAMLError as exc:
            mark = getattr(exc, "problem_mark", None)
            location = (
                SourceLocation(file, mark.line + 1, mark.column + 1)
                if mark
                else SourceLocation(file)
            )
            raise OptionError(
                "invalid YAML", location, "write 'predicate: cost' per line"
            ) from None
    else:
        import tomllib  # only when a file is given

        try:
            data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            raise OptionError(
                f"invalid TOML: {exc}", SourceLocation(file), "write 'predicate = cost' per line"
            ) from None
    if not isinstance(data, dict) or not data:
        raise OptionError(
            "the cost file maps no predicate to a cost",
            SourceLocation(file),
            "write 'predicate = cost'",
        )
    costs = updates_costs(task, predicates)
    for key, value in data.items():
        name = str(key).lower()
        where = locate(text, file, str(key))
        if name not in task.domain.predicates:
            raise OptionError(
                f"unknown predicate '{key}' in cost file",
                where,
                f"the domain '{task.domain.name}' has: {', '.join(task.domain.predicate_order)}",
            )
        if (
            isinstance(value, bool)
            or not isinstance(value, int | float)
            or not math.isfinite(value)
            or value < 0
        ):
            raise OptionError(
                f"cost of '{key}' must be a finite non-negative number, got {value!r}",
                where,
                f"e.g. {key} = 1.5 (0 makes revealing it free)",
            )
        if name in costs:
            costs[name] = float(value)
    return costs
