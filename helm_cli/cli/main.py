"""The `helm-cli` command group."""

from __future__ import annotations

import click

from helm_cli import __version__
from helm_cli.cli.abstract import abstract_command
from helm_cli.cli.batch import batch_command
from helm_cli.cli.common import HelmGroup
from helm_cli.cli.demo import demo_command
from helm_cli.cli.explain import explain_command
from helm_cli.cli.foils import foils_command
from helm_cli.cli.lattice import lattice_command
from helm_cli.cli.plan import plan_command
from helm_cli.cli.validate import validate_command


@click.group(cls=HelmGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="helm-cli")
def cli() -> None:
    """Explain AI plans to users who know the task at a coarser level of detail (HELM)."""


for command in (
    validate_command,
    lattice_command,
    abstract_command,
    explain_command,
    batch_command,
    demo_command,
    plan_command,
    foils_command,
):
    cli.add_command(command)


def main() -> None:
    cli(prog_name="helm-cli")
