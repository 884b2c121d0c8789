"""The `helm-cli` command group, which imports a command's module only when that command runs.

helm-cli is started once per problem from shells, batch scripts and CI, so start-up is what users
feel: importing every command (and with them rich, python-sat, the search modules...) to print
``--version`` or run ``validate`` used to cost more than the work itself. This follows click's
documented lazy-loading pattern ("Lazily Loading Subcommands"): the group knows each command by
name and imports it on first use.

To add a command, add one line to :data:`COMMANDS`::

    "name": Entry("helm_cli.cli.module:attribute", "The first paragraph of its docstring."),

The short help is the first paragraph of the command's docstring, copied so that ``--help`` can
list every command without importing them (tests/test_startup.py checks the copy matches).
"""

from __future__ import annotations

import importlib
import sys
from gettext import gettext as _
from typing import NamedTuple

import click

from helm_cli import __version__
from helm_cli.cli.common import ExitCode, HelmGroup, report_interrupted


class Entry(NamedTuple):
    target: str  # "module:attribute" of the click command
    help: str  # the first paragraph of the command's docstring (what `helm-cli --help` shows)


COMMANDS: dict[str, Entry] = {
    "validate": Entry(
        "helm_cli.cli.validate:validate_command",
        "Validate plans: exit 0 when all are valid, 1 when some are not, 2 on bad input.",
    ),
    "lattice": Entry(
        "helm_cli.cli.lattice:lattice_command",
        "Show ℙ, the lattice of user models, and which nodes could have proposed the foils.",
    ),
    "abstract": Entry(
        "helm_cli.cli.abstract:abstract_command",
        "Write abstract models as PDDL: one node (--node, --level) or a whole lattice (--all).",
    ),
    "explain": Entry(
        "helm_cli.cli.explain:explain_command",
        "Find the cheapest predicates to reveal so that every foil visibly fails.",
    ),
    "batch": Entry(
        "helm_cli.cli.batch:batch_command",
        "Run explain requests from a JSON-lines manifest, one JSON result per line, in order.",
    ),
    "demo": Entry(
        "helm_cli.cli.demo:demo_command",
        "Run the shipped examples: each command as you can copy it, then its output.",
    ),
    "plan": Entry(
        "helm_cli.cli.plan:plan_command",
        "The robot's plan, from Fast Downward in a separate process (the planners extra).",
    ),
    "foils": Entry(
        "helm_cli.cli.foils:foils_command",
        "Write N foils: plans invalid in the robot's model and valid in the user's (abstract) one.",
    ),
    "bench": Entry(
        "helm_cli.cli.bench:bench_command",
        "Run a benchmark suite; write table.md, runs.csv, runs.json and greedy.png into --out.",
    ),
}


def load_command(name: str) -> click.Command:
    module_name, attribute = COMMANDS[name].target.split(":")
    command = getattr(importlib.import_module(module_name), attribute)
    if not isinstance(command, click.Command):
        raise TypeError(f"{COMMANDS[name].target} is not a click command")
    return command


class LazyGroup(HelmGroup):
    """A group whose commands come from :data:`COMMANDS`, imported when first asked for.

    It is a :class:`HelmGroup`, so usage errors (an unknown command included) and Ctrl-C while a
    command's module is imported come out in the project's format."""

    def list_commands(self, ctx: click.Context) -> list[str]:
        return sorted({*super().list_commands(ctx), *COMMANDS})

    def get_command(self, ctx: click.Context, cmd_name: str) -> click.Command | None:
        if cmd_name not in self.commands and cmd_name in COMMANDS:
            self.add_command(load_command(cmd_name), cmd_name)
        return super().get_command(ctx, cmd_name)

    def resolve_command(
        self, ctx: click.Context, args: list[str]
    ) -> tuple[str | None, click.Command | None, list[str]]:
        """click suggests near names from the commands loaded so far; suggest from them all."""
        try:
            return super().resolve_command(ctx, args)
        except click.exceptions.NoSuchCommand as error:
            raise click.exceptions.NoSuchCommand(
                error.command_name, possibilities=self.list_commands(ctx), ctx=ctx
            ) from None

    def format_commands(self, ctx: click.Context, formatter: click.HelpFormatter) -> None:
        """The command list of ``--help`` from the registry's short help, importing nothing."""
        rows: list[tuple[str, click.Command]] = []
        for name in self.list_commands(ctx):
            command = self.commands.get(name) or click.Command(name, help=COMMANDS[name].help)
            if not command.hidden:
                rows.append((name, command))
        if rows:
            limit = formatter.width - 6 - max(len(name) for name, _ in rows)
            with formatter.section(_("Commands")):
                formatter.write_dl([(n, c.get_short_help_str(limit)) for n, c in rows])


@click.group(cls=LazyGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="helm-cli")
def cli() -> None:
    """Explain AI plans to users who know the task at a coarser level of detail (HELM)."""


def main() -> None:
    # HelmGroup.main turns Ctrl-C into exit 130 once click runs; this covers the moments
    # before and after it (no traceback whenever the user presses Ctrl-C)
    try:
        cli(prog_name="helm-cli")
    except KeyboardInterrupt:
        report_interrupted()
        sys.exit(ExitCode.INTERRUPTED)
