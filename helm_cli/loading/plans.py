"""Plan files: the IPC format and Fast Downward's ``sas_plan`` (the same, with a cost comment).

One ``(name arg1 ... argN)`` per line, case-insensitive, ``;`` starts a comment; a trailing
``; cost = N (unit cost)`` line is the planner's claim of the plan's cost, kept for reporting.
Steps are checked against the task here, so that every error names the plan file's line.
"""

from __future__ import annotations

import contextlib
import os
import re
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from helm_cli.errors import PDDLSemanticError, PlanFormatError, SourceLocation, excerpt
from helm_cli.loading.load import read_text
from helm_cli.loading.task import ActionSchema, Task, atom_text

if TYPE_CHECKING:
    from pathlib import Path

_COST = re.compile(r";\s*cost\s*=\s*([0-9.eE+-]+)")
_WORD = re.compile(r"\S+")
_STEP = re.compile(r"^\s*(?:\d+(?:\.\d+)?\s*:\s*)?\((?P<body>[^()]*)\)\s*(?:\[[^\]]*\])?\s*$")


@dataclass(frozen=True)
class PlanStep:
    name: str
    args: tuple[str, ...]
    line: int
    column: int
    # column of the action name, then of each argument (empty when built by hand)
    word_columns: tuple[int, ...] = field(default=(), compare=False, repr=False)

    def text(self) -> str:
        return "(" + " ".join((self.name, *self.args)) + ")"


@dataclass(frozen=True)
class Plan:
    file: str
    steps: tuple[PlanStep, ...]
    declared_cost: float | None = None

    @property
    def name(self) -> str:
        return os.path.basename(self.file)


def parse_plan_text(text: str, file: str) -> Plan:
    steps: list[PlanStep] = []
    declared: float | None = None
    for number, raw in enumerate(text.splitlines(), start=1):
        step, cost = parse_line(raw, number, file)
        if cost is not None:
            declared = cost
        if step is not None:
            steps.append(step)
    return Plan(file, tuple(steps), declared)


def parse_line(raw: str, number: int, file: str) -> tuple[PlanStep | None, float | None]:
    """One line of a plan file: its step (None for a blank or comment line) and the cost its
    comment declares (None when it declares none)."""
    declared: float | None = None
    code, _, comment = raw.partition(";")
    if comment:
        match = _COST.match(";" + comment)
        if match:
            with contextlib.suppress(ValueError):
                declared = float(match.group(1))
    if not code.strip():
        return None, declared
    match = _STEP.match(code)
    if match is None:
        column = len(code) - len(code.lstrip()) + 1
        raise PlanFormatError(
            f"expected a plan step '(action arg ...)', found {excerpt(code.strip())!r}",
            SourceLocation(file, number, column),
            "one ground action per line in parentheses; ';' starts a comment",
        )
    column = code.index("(") + 1
    body_start = match.start("body")
    found = list(_WORD.finditer(match.group("body")))
    words = [w.group().lower() for w in found]
    if not words:
        raise PlanFormatError(
            "empty plan step '()'",
            SourceLocation(file, number, column),
            "name an action and its arguments, e.g. (move r1 a b), or delete the line",
        )
    columns = tuple(body_start + w.start() + 1 for w in found)
    return PlanStep(words[0], tuple(words[1:]), number, column, columns), declared


def read_plan(path: str | Path) -> Plan:
    return parse_plan_text(read_text(path, "plan"), str(path))


def check_plan(task: Task, plan: Plan) -> None:
    """Every step names an action of the domain with the right number of well-typed objects,
    and the problem gives a value for the step's action cost when that is a function."""
    for index, step in enumerate(plan.steps, start=1):
        check_step(task, plan.file, step, index)


def check_step(task: Task, file: str, step: PlanStep, index: int) -> None:
    """:func:`check_plan` for step ``index`` (1-based) of the plan in ``file``."""
    domain = task.domain
    types = task.object_types
    where = SourceLocation(file, step.line, step.column)
    schema = domain.actions.get(step.name)
    if schema is None:
        raise PlanFormatError(
            f"step {index}: unknown action '{step.name}'",
            _word(file, step, 0),
            f"the domain '{domain.name}' has: {', '.join(domain.actions)}",
        )
    if len(step.args) != schema.arity:
        raise PlanFormatError(
            f"step {index}: '{step.name}' takes {schema.arity} argument(s), {len(step.args)} given",
            where,
            f"the action is {_action_signature(schema)}",
        )
    for position, (arg, param) in enumerate(zip(step.args, schema.params, strict=True), 1):
        actual = types.get(arg)
        if actual is None:
            raise PlanFormatError(
                f"step {index}: unknown object '{arg}'",
                _word(file, step, position),
                "objects come from the problem's :objects and the domain's :constants",
            )
        if not any(domain.is_subtype(actual, t) for t in param.types):
            raise PlanFormatError(
                f"step {index}: argument {position} of '{step.name}' ({param.name}) must be "
                f"{' or '.join(param.types)}, but '{arg}' is {actual}",
                _word(file, step, position),
                f"check the order of the arguments: {_action_signature(schema)}",
            )
    _check_cost_value(task, schema, step, index, where)


def _word(file: str, step: PlanStep, index: int) -> SourceLocation:
    """Where word ``index`` of the step (0: the action name) starts, else the step's ``(``."""
    if index < len(step.word_columns):
        return SourceLocation(file, step.line, step.word_columns[index])
    return SourceLocation(file, step.line, step.column)


def _action_signature(schema: ActionSchema) -> str:
    params = "".join(
        f" {p.name}" + (f" - {' or '.join(p.types)}" if p.types != ("object",) else "")
        for p in schema.params
    )
    return f"({schema.name}{params})"


def _check_cost_value(
    task: Task, schema: ActionSchema, step: PlanStep, index: int, where: SourceLocation
) -> None:
    """A step whose cost ``(f args)`` has no ``(= (f args) N)`` in the problem cannot be costed."""
    term = schema.cost
    if not task.domain.uses_action_costs or term is None or term.function is None:
        return
    binding = {p.name: a for p, a in zip(schema.params, step.args, strict=True)}
    key = (term.function, *(binding.get(a, a) for a in term.args))
    if key not in task.problem.function_values:
        raise PDDLSemanticError(
            f"step {index}: the cost {atom_text(key)} of '{step.name}' has no value in "
            f"{os.path.basename(task.problem.file)}",
            where,
            f"add (= {atom_text(key)} N) to the problem's :init",
        )
