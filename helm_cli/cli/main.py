"""The `helm-cli` command group."""

from __future__ import annotations

import click

from helm_cli import __version__
from helm_cli.cli.validate import validate_command


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="helm-cli")
def cli() -> None:
    """Explain AI plans to users who know the task at a coarser level of detail (HELM)."""


cli.add_command(validate_command)


def main() -> None:
    cli(prog_name="helm-cli")
