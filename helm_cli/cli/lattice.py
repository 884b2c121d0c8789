"""`helm-cli lattice DOMAIN PROBLEM [FOIL...]`"""

from __future__ import annotations

from pathlib import Path

import click

from helm_cli.abstraction.consistency import FoilStatus
from helm_cli.abstraction.report import lattice_report
from helm_cli.abstraction.setup import LatticeChoice, build_lattice, load_foils
from helm_cli.cli.common import (
    ExitCode,
    conflict_budget_option,
    emit_json,
    handle_errors,
    input_file,
    json_option,
    lattice_options,
    semantics_option,
    stdout,
)
from helm_cli.compiling.compiled import CompiledTask
from helm_cli.loading.load import load_task
from helm_cli.render.lattice import lattice_dot, lattice_json, lattice_text
from helm_cli.semantics.abstract import AbstractChecker
from helm_cli.semantics.validation import Semantics


@click.command("lattice")
@click.argument("domain", type=input_file)
@click.argument("problem", type=input_file)
@click.argument("foils", nargs=-1, type=input_file)
@lattice_options
@semantics_option
@conflict_budget_option
@json_option
@click.option(
    "--dot", "dot_file", type=click.Path(dir_okay=False), help="Write the lattice as Graphviz DOT."
)
@handle_errors
def lattice_command(
    domain: str,
    problem: str,
    foils: tuple[str, ...],
    abstract: str | None,
    abstract_file: str | None,
    abstract_random: float | None,
    seed: int | None,
    lattice_file: str | None,
    semantics: str,
    conflict_budget: int,
    as_json: bool,
    dot_file: str | None,
) -> int:
    """Show ℙ, the lattice of user models, and which nodes could have proposed the foils.

    Exit 0 when 𝕄_min is non-empty (or no foils are given), 1 when no node is consistent with
    the foils, 2 on bad input, 3 when a validity check hit its resource limit.
    """
    compiled = CompiledTask(load_task(domain, problem))
    choice = LatticeChoice(abstract, abstract_file, abstract_random, seed, lattice_file)
    lattice = build_lattice(compiled, choice)
    checker = AbstractChecker(compiled, Semantics(semantics), conflict_budget)
    report = lattice_report(compiled, lattice, checker, load_foils(compiled, foils))
    if dot_file is not None:
        Path(dot_file).write_text(lattice_dot(report), encoding="utf-8")
    if as_json:
        emit_json(lattice_json(report))
    else:
        stdout().print(lattice_text(report))
    if report.result is None:
        return ExitCode.OK
    if report.result.undecided or any(
        f.status is FoilStatus.UNDECIDED for f in report.result.foils
    ):
        return ExitCode.TIMEOUT
    return ExitCode.OK if report.result.minimal else ExitCode.NEGATIVE
