"""What every command shares: exit codes, options, error reporting and output."""

from __future__ import annotations

import functools
import json
import sys
import traceback
import warnings
from collections.abc import Callable
from enum import IntEnum
from typing import Any, ParamSpec, TypeVar

import click
from rich.console import Console

from helm_cli.errors import HelmError, PDDLWarning
from helm_cli.semantics.validation import Semantics

P = ParamSpec("P")
R = TypeVar("R")


class ExitCode(IntEnum):
    OK = 0  # valid / explained
    NEGATIVE = 1  # some plan invalid, nothing to explain, no explanation
    BAD_INPUT = 2  # a file or option is wrong: one-line error, no traceback
    TIMEOUT = 3  # resource limit hit before optimality was proven
    INTERNAL = 4  # a bug in helm-cli: says so and shows the traceback


PIPE_WIDTH = 160  # rich assumes 80 columns off a terminal; tables need more to stay readable


def stdout() -> Console:
    console = Console(highlight=False, soft_wrap=True)
    if not console.is_terminal:
        console.width = PIPE_WIDTH
    return console


def stderr() -> Console:
    return Console(stderr=True, highlight=False, soft_wrap=True)


def report_error(error: HelmError) -> None:
    where = f"{error.location}: " if error.location else ""
    click.echo(f"error: {where}{error.message}", err=True)
    if error.hint:
        click.echo(f"  hint: {error.hint}", err=True)


def _show_warning(message: Warning | str, category: type[Warning], *_: Any, **__: Any) -> None:
    """``warning: FILE:LINE:COL: ...``, one line on stderr; other warnings as Python shows them."""
    if isinstance(message, PDDLWarning):
        click.echo(f"warning: {message}", err=True)
    else:
        click.echo(warnings.formatwarning(message, category, "", 0).strip(), err=True)


def handle_errors(command: Callable[P, int]) -> Callable[P, None]:
    """Turn a command's return value into its exit code and HelmErrors into exit 2."""

    @functools.wraps(command)
    def wrapper(*args: P.args, **kwargs: P.kwargs) -> None:
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("always", PDDLWarning)
                warnings.showwarning = _show_warning
                code = command(*args, **kwargs)
        except HelmError as error:
            report_error(error)
            sys.exit(ExitCode.BAD_INPUT)
        except (click.exceptions.Exit, click.ClickException, KeyboardInterrupt):
            raise
        except Exception:
            click.echo(
                "internal error: helm-cli hit a bug; please report it with this traceback:",
                err=True,
            )
            click.echo(traceback.format_exc(), err=True)
            sys.exit(ExitCode.INTERNAL)
        sys.exit(int(code))

    return wrapper


def emit_json(document: dict[str, Any]) -> None:
    click.echo(json.dumps(document, indent=2, sort_keys=False))


semantics_option = click.option(
    "--semantics",
    type=click.Choice([s.value for s in Semantics]),
    default=Semantics.NOOP.value,
    show_default=True,
    help="noop: a failed precondition leaves the state unchanged (the paper's); "
    "strict: the plan fails there (PDDL/VAL).",
)
json_option = click.option(
    "--json", "as_json", is_flag=True, help="Print one JSON document, nothing else."
)

input_file = click.Path(exists=False, dir_okay=False, path_type=str)


def lattice_options(command: Callable[P, R]) -> Callable[P, R]:
    """ℙ options and --lattice, shared by lattice, abstract and explain."""
    decorators = [
        click.option(
            "--abstract", "abstract", metavar="P1,P2,...", help="Abstractable predicates ℙ."
        ),
        click.option(
            "--abstract-file", type=input_file, help="ℙ from a file, one predicate per line."
        ),
        click.option(
            "--abstract-random",
            type=float,
            metavar="FRACTION",
            help="ℙ: this fraction of the domain's predicates, picked with --seed.",
        ),
        click.option("--seed", type=int, help="Seed for --abstract-random (default 0)."),
        click.option(
            "--lattice",
            "lattice_file",
            type=input_file,
            help="Custom lattice: TOML with [levels.NAME] unknown = [...].",
        ),
    ]
    for decorator in reversed(decorators):
        command = decorator(command)
    return command


conflict_budget_option = click.option(
    "--conflict-budget",
    type=click.IntRange(min=0),
    default=100_000,
    show_default=True,
    help="SAT conflicts allowed per validity check before it is reported undecided (0: no limit).",
)
