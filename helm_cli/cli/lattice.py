"""`helm-cli lattice DOMAIN PROBLEM [FOIL...]`"""

from __future__ import annotations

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
    verbose_option,
)
from helm_cli.cli.progress import ProgressLine
from helm_cli.compiling.compiled import CompiledTask
from helm_cli.loading.load import load_task
from helm_cli.outputs import check_writable, write_output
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
@click.option("--dot", "dot_file", metavar="FILE", help="Write the lattice as Graphviz DOT.")
@verbose_option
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
    verbose: bool,
) -> int:
    """Show ℙ, the lattice of user models, and which nodes could have proposed the foils.

    Exit 0 when 𝕄_min is non-empty (or no foils are given), 1 when no node is consistent with
    the foils, 2 on bad input, 3 when a validity check hit its resource limit.
    """
    if dot_file is not None:
        check_writable(dot_file, "file", "--dot")
    with ProgressLine() as progress:
        progress.phase(f"loading {domain} and {problem}")
        compiled = CompiledTask(load_task(domain, problem))
        choice = LatticeChoice(abstract, abstract_file, abstract_random, seed, lattice_file)
        lattice = build_lattice(compiled, choice)
        checker = AbstractChecker(compiled, Semantics(semantics), conflict_budget)
        loaded = load_foils(compiled, foils)
        progress.phase(f"checking {len(loaded)} foil(s) in the lattice's nodes")
        report = lattice_report(compiled, lattice, checker, loaded)
    if dot_file is not None:
        write_output(dot_file, lattice_dot(report))
    if as_json:
        emit_json(lattice_json(report))
    else:
        stdout().print(lattice_text(report, verbose))
    if report.result is None:
        return ExitCode.OK
    if report.result.undecided or any(
        f.status is FoilStatus.UNDECIDED for f in report.result.foils
    ):
        return ExitCode.TIMEOUT
    return ExitCode.OK if report.result.minimal else ExitCode.NEGATIVE
