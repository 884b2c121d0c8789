"""Plan files: the IPC format and Fast Downward's ``sas_plan`` (the same, with a cost comment).

One ``(name arg1 ... argN)`` per line, case-insensitive, ``;`` starts a comment; a trailing
``; cost = N (unit cost)`` line is the planner's claim of the plan's cost, kept for reporting.
Steps are checked against the task here, so that every error names the plan file's line.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from helm_cli.errors import PlanFormatError, SourceLocation
from helm_cli.loading.load import read_text
from helm_cli.loading.task import Task

_COST = re.compile(r";\s*cost\s*=\s*([0-9.eE+-]+)")
_STEP = re.compile(r"^\s*(?:\d+(?:\.\d+)?\s*:\s*)?\((?P<body>[^()]*)\)\s*(?:\[[^\]]*\])?\s*$")


@dataclass(frozen=True)
class PlanStep:
    name: str
    args: tuple[str, ...]
    line: int
    column: int

    def text(self) -> str:
        return "(" + " ".join((self.name, *self.args)) + ")"


@dataclass(frozen=True)
class Plan:
    file: str
    steps: tuple[PlanStep, ...]
    declared_cost: float | None = None

    @property
    def name(self) -> str:
        return Path(self.file).name


def parse_plan_text(text: str, file: str) -> Plan:
    steps: list[PlanStep] = []
    declared: float | None = None
    for number, raw in enumerate(text.splitlines(), start=1):
        code, _, comment = raw.partition(";")
        if comment:
            match = _COST.match(";" + comment)
            if match:
                try:
                    declared = float(match.group(1))
                except ValueError:
                    pass
        if not code.strip():
            continue
        match = _STEP.match(code)
        if match is None:
            column = len(code) - len(code.lstrip()) + 1
            raise PlanFormatError(
                f"expected a plan step '(action arg ...)', found {code.strip()!r}",
                SourceLocation(file, number, column),
                "one ground action per line in parentheses; ';' starts a comment",
            )
        words = match.group("body").lower().split()
        column = code.index("(") + 1
        if not words:
            raise PlanFormatError(
                "empty plan step '()'", SourceLocation(file, number, column), "name an action"
            )
        steps.append(PlanStep(words[0], tuple(words[1:]), number, column))
    return Plan(file, tuple(steps), declared)


def read_plan(path: str | Path) -> Plan:
    return parse_plan_text(read_text(path), str(path))


def check_plan(task: Task, plan: Plan) -> None:
    """Every step names an action of the domain with the right number of well-typed objects."""
    domain = task.domain
    types = task.object_types
    for index, step in enumerate(plan.steps, start=1):
        where = SourceLocation(plan.file, step.line, step.column)
        schema = domain.actions.get(step.name)
        if schema is None:
            raise PlanFormatError(
                f"step {index}: unknown action '{step.name}'",
                where,
                f"the domain '{domain.name}' has: {', '.join(domain.actions)}",
            )
        if len(step.args) != schema.arity:
            params = " ".join(p.name for p in schema.params)
            raise PlanFormatError(
                f"step {index}: '{step.name}' takes {schema.arity} argument(s), "
                f"{len(step.args)} given",
                where,
                f"the action is ({step.name}{' ' + params if params else ''})",
            )
        for position, (arg, param) in enumerate(zip(step.args, schema.params, strict=True), 1):
            actual = types.get(arg)
            if actual is None:
                raise PlanFormatError(
                    f"step {index}: unknown object '{arg}'",
                    where,
                    "objects come from the problem's :objects and the domain's :constants",
                )
            if not any(domain.is_subtype(actual, t) for t in param.types):
                raise PlanFormatError(
                    f"step {index}: argument {position} of '{step.name}' ({param.name}) must be "
                    f"{' or '.join(param.types)}, but '{arg}' is {actual}",
                    where,
                    "check the order of the arguments",
                )
