"""`helm-cli explain DOMAIN PROBLEM FOIL...`"""

from __future__ import annotations

import sys

import click

from helm_cli.abstraction.setup import LatticeChoice
from helm_cli.cli.common import (
    ExitCode,
    conflict_budget_option,
    emit_json,
    exclusive,
    handle_errors,
    input_file,
    interrupts,
    json_option,
    lattice_options,
    plain_stdout,
    requires,
    semantics_option,
    stdout,
    verbose_option,
)
from helm_cli.cli.progress import ProgressLine
from helm_cli.costs import COST_MODELS
from helm_cli.explain.request import ExplainReport, ExplainRequest, run_explain
from helm_cli.render.explain import explain_json, explain_markdown, explain_plain, explain_text
from helm_cli.search.problem import ExplanationProblem, SearchStatus
from helm_cli.search.registry import DEFAULT_METHOD, HEURISTIC_NAMES, METHODS


def exit_code(report: ExplainReport) -> ExitCode:
    if report.abstraction.undecided:
        return ExitCode.TIMEOUT
    if report.search is None or not report.explanations:
        return ExitCode.TIMEOUT if report.stopped else ExitCode.NEGATIVE
    if report.search.status is SearchStatus.UNDECIDED:
        return ExitCode.TIMEOUT
    if report.stopped and not report.search.optimal:
        return ExitCode.TIMEOUT
    return ExitCode.OK


@click.command("explain")
@click.argument("domain", type=input_file)
@click.argument("problem", type=input_file)
@click.argument("foils", nargs=-1, required=True, type=input_file)
@click.option("--plan", type=input_file, help="The robot's plan; must be valid.")
@lattice_options
@click.option("--user", help="Explain to this level of --lattice instead of 𝕄_min.")
@click.option(
    "--method", type=click.Choice(list(METHODS)), default=DEFAULT_METHOD, show_default=True
)
@click.option(
    "--heuristic",
    type=click.Choice(list(HEURISTIC_NAMES)),
    help="For --method astar (default hitting-set).",
)
@click.option(
    "-k",
    "k",
    type=int,
    default=1,
    show_default=True,
    help="Enumerate the k cheapest minimal explanations.",
)
@semantics_option
@click.option(
    "--cost-model", type=click.Choice(list(COST_MODELS)), help="updates (default) or unit."
)
@click.option(
    "--costs",
    "costs_file",
    type=input_file,
    help="TOML/YAML: predicate = cost; the others keep their updates cost.",
)
@click.option(
    "--timeout",
    type=float,
    help="Seconds for the search (0: no limit); on expiry the best explanation so far is "
    "returned, exit 3.",
)
@conflict_budget_option
@json_option
@click.option("--markdown", is_flag=True, help="Print Markdown instead of text.")
@verbose_option
@handle_errors
def explain_command(
    domain: str,
    problem: str,
    foils: tuple[str, ...],
    plan: str | None,
    abstract: str | None,
    abstract_file: str | None,
    abstract_random: float | None,
    seed: int | None,
    lattice_file: str | None,
    user: str | None,
    method: str,
    heuristic: str | None,
    k: int,
    semantics: str,
    cost_model: str | None,
    costs_file: str | None,
    timeout: float | None,
    conflict_budget: int,
    as_json: bool,
    markdown: bool,
    verbose: bool,
) -> int:
    """Find the cheapest predicates to reveal so that every foil visibly fails.

    Exit 0 explained, 1 nothing to explain or no explanation, 2 bad input, 3 timeout (or a
    resource limit) before optimality was proven, 130 interrupted before the search.
    """
    exclusive(("--json", as_json), ("--markdown", markdown))
    exclusive(("--costs", costs_file), ("--cost-model", cost_model))
    requires("--heuristic", heuristic, "--method astar", method == "astar")
    request = ExplainRequest(
        domain=domain,
        problem=problem,
        foils=foils,
        plan=plan,
        lattice=LatticeChoice(abstract, abstract_file, abstract_random, seed, lattice_file),
        user=user,
        method=method,
        heuristic=(heuristic or "hitting-set") if method == "astar" else "",
        k=k,
        semantics=semantics,
        cost_model=cost_model or "updates",
        costs_file=costs_file,
        timeout=timeout,
        conflict_budget=conflict_budget,
    )
    with interrupts() as ctrl_c, ProgressLine() as progress:
        ctrl_c.on_first = progress.stop_requested

        def searching(problem: ExplanationProblem) -> None:
            ctrl_c.attach(problem)
            progress.watch(problem)

        report = run_explain(request, searching, on_phase=progress.phase)
    if as_json:
        emit_json(explain_json(report))
    elif markdown:
        click.echo(explain_markdown(report, verbose), nl=False)
    elif plain_stdout():  # the common case in scripts and CI: no rich import, no rendering
        sys.stdout.write(explain_plain(report, verbose))
    else:
        stdout().print(explain_text(report, verbose))
    return exit_code(report)
