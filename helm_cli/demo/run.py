"""Running a scenario's steps through helm-cli's own command group, in this process.

In-process keeps the demo fast (one start-up) and exact: each step is the very command line the
demo prints, handed to the same click group a shell would reach.
"""

from __future__ import annotations

import contextlib
import io
import shlex
from dataclasses import dataclass
from pathlib import Path

import click

from helm_cli.demo.examples import display_path
from helm_cli.demo.scenarios import Example, Step


@dataclass(frozen=True)
class StepRun:
    step: Step
    argv: tuple[str, ...]
    exit_code: int
    output: str | None  # the captured stdout; None when it went straight to the terminal

    @property
    def command(self) -> str:
        return command_line(self.argv)

    @property
    def as_expected(self) -> bool:
        return self.exit_code == self.step.expect


def command_line(argv: tuple[str, ...]) -> str:
    """A shell command line a user can copy."""
    return shlex.join(("helm-cli", *argv))


def step_argv(step: Step, root: Path, cwd: Path) -> tuple[str, ...]:
    """The step's arguments with example files as paths a user can type in ``cwd``."""
    return tuple(
        display_path(root / arg.path, cwd) if isinstance(arg, Example) else arg for arg in step.args
    )


def run_step(group: click.Command, step: Step, argv: tuple[str, ...], capture: bool) -> StepRun:
    buffer = io.StringIO()
    redirect = contextlib.redirect_stdout(buffer) if capture else contextlib.nullcontext()
    code = 0
    with redirect:
        try:
            group.main(args=list(argv), prog_name="helm-cli", standalone_mode=False)
        except SystemExit as exit_:  # every helm-cli command ends with sys.exit(code)
            code = exit_.code if isinstance(exit_.code, int) else int(exit_.code is not None)
    return StepRun(step, argv, code, buffer.getvalue() if capture else None)
