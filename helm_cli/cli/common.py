"""What every command shares: exit codes, options, error reporting, interrupts and output paths.

Commands added later (plan, foils, bench, demo, ...) should use these rather than their own:
``HelmGroup`` formats click's usage errors like ours; ``handle_errors`` turns HelmErrors into
exit 2 and Ctrl-C into exit 130; ``outputs.check_writable`` refuses an output path before long
work; ``exclusive`` and ``requires`` turn meaningless option combinations into errors with a hint;
``interrupts`` lets a first Ctrl-C stop a search (keeping its best so far) and a second one quit.
"""

from __future__ import annotations

import contextlib
import functools
import os
import signal
import sys
import warnings
from collections.abc import Callable, Iterator, Sequence
from enum import IntEnum
from pathlib import Path
from typing import TYPE_CHECKING, Any, ParamSpec, Protocol, TypeVar

import click

from helm_cli.errors import HelmError, OptionError, PDDLWarning, SourceLocation, excerpt
from helm_cli.semantics import Semantics

if TYPE_CHECKING:
    from types import FrameType

    from rich.console import Console

P = ParamSpec("P")
R = TypeVar("R")


class ExitCode(IntEnum):
    OK = 0  # valid / explained
    NEGATIVE = 1  # some plan invalid, nothing to explain, no explanation
    BAD_INPUT = 2  # a file or option is wrong: one-line error, no traceback
    TIMEOUT = 3  # resource limit hit before optimality was proven
    INTERNAL = 4  # a bug in helm-cli: says so and shows the traceback
    INTERRUPTED = 130  # Ctrl-C outside a search (128 + SIGINT, as shells report it)


PIPE_WIDTH = 160  # rich assumes 80 columns off a terminal; tables need more to stay readable
MESSAGE_LIMIT = 1000  # characters of one error or hint line; a 5 MB one-line file stays readable
GENERIC_HINT = "run 'helm-cli COMMAND --help' for the options and arguments"


def stdout() -> Console:
    from rich.console import Console

    console = Console(highlight=False, soft_wrap=True)
    if not console.is_terminal:
        console.width = PIPE_WIDTH
    return console


def stderr() -> Console:
    from rich.console import Console

    return Console(stderr=True, highlight=False, soft_wrap=True)


# errors ---------------------------------------------------------------------------------------


def print_error(message: str, hint: str | None, location: str = "") -> None:
    """The one error format: ``error: WHERE: what is wrong`` then ``  hint: ...``, each bounded."""
    where = f"{location}: " if location else ""
    click.echo(f"error: {where}{excerpt(message, MESSAGE_LIMIT)}", err=True)
    click.echo(f"  hint: {excerpt(hint or GENERIC_HINT, MESSAGE_LIMIT)}", err=True)


# plain output -----------------------------------------------------------------------------------

# what makes rich treat a pipe as a terminal (rich 13 to 15): with any of these set, or a real
# terminal, output goes through rich; otherwise it is plain text, written without importing rich
_RICH_TERMINAL_ENV = ("FORCE_COLOR", "TTY_COMPATIBLE", "TTY_INTERACTIVE", "JUPYTER_COLUMNS")


def plain_stdout() -> bool:
    """Whether stdout gets plain text: not a terminal, and nothing tells rich to treat it as one.

    Rich prints styled text to such a stream as the bare characters (no wrapping: soft_wrap), so
    commands can write the text themselves and skip importing and rendering rich.
    """
    return plain_stream(sys.stdout)


def plain_stream(stream: Any) -> bool:
    """:func:`plain_stdout` for any stream (stderr: whether rich would show a spinner there)."""
    if any(os.environ.get(name) for name in _RICH_TERMINAL_ENV):
        return False
    try:
        return not stream.isatty()
    except (AttributeError, ValueError):
        return False


def report_error(error: HelmError) -> None:
    print_error(error.message, error.hint, str(error.location) if error.location else "")


def report_interrupted() -> None:
    click.echo("interrupted", err=True)


def _param_name(param: click.Parameter | None) -> str:
    if isinstance(param, click.Option):
        return "/".join(param.opts)
    if param is not None:
        return param.human_readable_name
    return "a value"


def _usage(ctx: click.Context | None) -> str:
    if ctx is None:
        return GENERIC_HINT
    usage = ctx.get_usage().replace("Usage: ", "usage: ", 1)
    return f"{usage}  (see '{ctx.command_path} --help')"


def report_usage_error(error: click.UsageError) -> None:
    """click's three-line usage errors, in the project's format with a hint."""
    ctx = error.ctx
    message = error.message.rstrip(".")
    hint = _usage(ctx)
    if isinstance(error, click.NoSuchOption):
        command = ctx.command_path if ctx else "helm-cli"
        message = f"no such option '{error.option_name}' for '{command}'"
        if error.possibilities:
            hint = f"did you mean {' or '.join(error.possibilities)}? " + hint
    elif isinstance(error, click.exceptions.NoSuchCommand):
        message = f"no such command '{error.command_name}'"
        names = (
            ", ".join(ctx.command.list_commands(ctx))
            if ctx and isinstance(ctx.command, click.Group)
            else ""
        )
        hint = f"the commands are: {names}" if names else GENERIC_HINT
        if error.possibilities:
            hint = f"did you mean {' or '.join(error.possibilities)}? {hint}"
    elif isinstance(error, click.MissingParameter):
        kind = "argument" if isinstance(error.param, click.Argument) else "option"
        message = f"missing {kind} {_param_name(error.param)}"
    elif isinstance(error, click.BadParameter):
        param = error.param
        message = f"invalid value for {_param_name(param)}: {message}"
        if param is not None and isinstance(param.type, click.Choice):
            hint = "choose one of: " + ", ".join(str(c) for c in param.type.choices)
        elif param is not None and isinstance(param.type, click.types.IntParamType):
            hint = f"{_param_name(param)} takes a whole number; " + hint
        elif param is not None and isinstance(param.type, click.types.FloatParamType):
            hint = f"{_param_name(param)} takes a number; " + hint
    elif isinstance(error, click.BadOptionUsage):
        hint = f"{error.option_name} needs a value right after it; " + hint
    elif message.startswith("Got unexpected extra argument"):
        message = "too many arguments: " + message.split("(", 1)[-1].rstrip(")")
    print_error(message[:1].lower() + message[1:], hint)


class HelmGroup(click.Group):
    """A click group whose usage errors, HelmErrors and Ctrl-C come out in the project's format.

    click's own standalone mode prints three lines ending in ``Error: ...`` and turns Ctrl-C into
    ``Aborted!`` with exit 1, which here means "negative answer"; this runs click non-standalone
    and reports each case itself. It applies under ``CliRunner`` too, which calls ``main``.
    """

    def main(
        self,
        args: Sequence[str] | None = None,
        prog_name: str | None = None,
        complete_var: str | None = None,
        standalone_mode: bool = True,
        **extra: Any,
    ) -> Any:
        if not standalone_mode:
            return super().main(args, prog_name, complete_var, False, **extra)
        try:
            code = super().main(args, prog_name, complete_var, False, **extra)
        except click.exceptions.NoArgsIsHelpError as error:
            error.show()
            sys.exit(error.exit_code)
        except click.UsageError as error:
            report_usage_error(error)
            sys.exit(ExitCode.BAD_INPUT)
        except click.ClickException as error:
            print_error(error.format_message(), None)
            sys.exit(ExitCode.BAD_INPUT)
        except HelmError as error:  # raised while click converts a value (e.g. an input file)
            report_error(error)
            sys.exit(ExitCode.BAD_INPUT)
        except (click.Abort, KeyboardInterrupt):
            report_interrupted()
            sys.exit(ExitCode.INTERRUPTED)
        sys.exit(code if isinstance(code, int) else 0)


def _show_warning(message: Warning | str, category: type[Warning], *_: Any, **__: Any) -> None:
    """``warning: FILE:LINE:COL: ...``, one line on stderr; other warnings as Python shows them."""
    if isinstance(message, PDDLWarning):
        click.echo(f"warning: {excerpt(str(message), MESSAGE_LIMIT)}", err=True)
    else:
        click.echo(warnings.formatwarning(message, category, "", 0).strip(), err=True)


def handle_errors(command: Callable[P, int]) -> Callable[P, None]:
    """Turn a command's return value into its exit code, HelmErrors into exit 2, Ctrl-C into 130."""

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
        except KeyboardInterrupt:
            report_interrupted()
            sys.exit(ExitCode.INTERRUPTED)
        except BrokenPipeError:  # `helm-cli ... | head`: the reader left; no traceback
            with contextlib.suppress(OSError):
                os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
            sys.exit(128 + 13)
        except (click.exceptions.Exit, click.ClickException):
            raise
        except Exception:
            import traceback

            click.echo(
                "internal error: helm-cli hit a bug; please report it with this traceback:",
                err=True,
            )
            click.echo(traceback.format_exc(), err=True)
            sys.exit(ExitCode.INTERNAL)
        sys.exit(int(code))

    return wrapper


# interrupts -------------------------------------------------------------------------------------


class Stoppable(Protocol):
    def request_stop(self) -> None: ...


class Interrupts:
    """Ctrl-C policy: with a search attached, the first Ctrl-C stops it (best so far, exit 3)
    and a second one quits; otherwise Ctrl-C quits at once (exit 130, via handle_errors)."""

    def __init__(self) -> None:
        self.target: Stoppable | None = None
        self.requested = False
        self.on_first: Callable[[], None] | None = None

    def attach(self, target: Stoppable) -> None:
        self.target = target

    def detach(self) -> None:
        self.target = None

    def handle(self, signum: int, frame: FrameType | None) -> None:
        if self.target is None or self.requested:
            raise KeyboardInterrupt
        self.requested = True
        self.target.request_stop()
        if self.on_first is not None:
            self.on_first()


@contextlib.contextmanager
def interrupts() -> Iterator[Interrupts]:
    policy = Interrupts()
    previous = signal.signal(signal.SIGINT, policy.handle)
    try:
        yield policy
    finally:
        signal.signal(signal.SIGINT, previous)


# option checks ----------------------------------------------------------------------------------


def exclusive(*options: tuple[str, object]) -> None:
    """At most one of these options: ``exclusive(("--json", as_json), ("--markdown", md))``."""
    given = [name for name, value in options if value not in (None, False, ())]
    if len(given) > 1:
        raise OptionError(
            f"{' and '.join(given)} cannot be combined",
            None,
            f"give only one of {', '.join(name for name, _ in options)}",
        )


def executor_options(unit: str) -> Callable[[Callable[P, R]], Callable[P, R]]:
    """``--jobs`` and ``--scheduler``: batch and bench run on one executor layer, so they take
    its options alike (checked together by :func:`check_executor_options`)."""

    def decorate(command: Callable[P, R]) -> Callable[P, R]:
        command = click.option(
            "--scheduler",
            metavar="ADDRESS",
            help=f"Run the {unit} on a Dask cluster: tcp://HOST:PORT of a 'dask scheduler', "
            "or local:N to start N local worker processes (needs helm-cli[cluster]).",
        )(command)
        return click.option(
            "--jobs",
            "-j",
            type=click.IntRange(min=1),
            default=1,
            show_default=True,
            help=f"Run the {unit} in this many parallel local processes (at least 1).",
        )(command)

    return decorate


def check_executor_options(ctx: click.Context, scheduler: str | None) -> None:
    """``--jobs`` has a default, so only an explicit one conflicts with ``--scheduler``."""
    if scheduler and ctx.get_parameter_source("jobs") is not click.core.ParameterSource.DEFAULT:
        raise OptionError("--jobs and --scheduler exclude each other", None, "give one of them")


def requires(option: str, given: object, needed: str, present: bool) -> None:
    """``option`` only means something together with ``needed``."""
    if given not in (None, False, ()) and not present:
        raise OptionError(
            f"{option} only applies with {needed}",
            None,
            f"add {needed}, or drop {option}",
        )


def emit_json(document: dict[str, Any]) -> None:
    import json

    click.echo(json.dumps(document, indent=2, sort_keys=False))


# options ----------------------------------------------------------------------------------------


class InputFile(click.ParamType):  # type: ignore[type-arg]
    """An input file argument: a folder is refused in the project's format; a missing file is
    reported where it is read (so that every error names the file)."""

    name = "file"

    def convert(self, value: Any, param: click.Parameter | None, ctx: click.Context | None) -> str:
        text = str(os.fspath(value))
        if os.path.isdir(text):
            what = param.human_readable_name if param is not None else "this argument"
            raise OptionError(
                "is a folder, not a file",
                SourceLocation(text),
                f"{what} names a file, e.g. {Path(text) / 'domain.pddl'}",
            )
        return text


input_file = InputFile()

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
verbose_option = click.option(
    "-v", "--verbose", is_flag=True, help="List everything instead of summarising long lists."
)


def lattice_options(command: Callable[P, R]) -> Callable[P, R]:
    """ℙ options and --lattice, shared by lattice, abstract and explain."""
    return lattice_options_seeded("Seed for --abstract-random (default 0).")(command)


def lattice_options_seeded(seed_help: str) -> Callable[[Callable[P, R]], Callable[P, R]]:
    """The same options, where ``--seed`` also seeds something else (``foils``)."""
    return functools.partial(_lattice_options, seed_help=seed_help)


def _lattice_options(command: Callable[P, R], seed_help: str) -> Callable[P, R]:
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
        click.option("--seed", type=int, help=seed_help),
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
    help="SAT conflicts allowed per validity check before it is reported undecided "
    "(0: no limit, like --timeout 0).",
)
