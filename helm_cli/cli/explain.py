"""`helm-cli explain DOMAIN PROBLEM FOIL...`"""

from __future__ import annotations

import signal
import sys
import threading
from types import FrameType

import click

from helm_cli.abstraction.setup import LatticeChoice
from helm_cli.cli.common import (
    ExitCode,
    conflict_budget_option,
    emit_json,
    handle_errors,
    input_file,
    json_option,
    lattice_options,
    plain_stdout,
    plain_stream,
    semantics_option,
    stderr,
    stdout,
)
from helm_cli.costs import COST_MODELS
from helm_cli.explain.request import ExplainReport, ExplainRequest, run_explain
from helm_cli.render.explain import explain_json, explain_markdown, explain_plain, explain_text
from helm_cli.search.problem import ExplanationProblem, SearchStatus
from helm_cli.search.registry import DEFAULT_METHOD, HEURISTIC_NAMES, METHODS


class _Spinner:
    """rich's transient status on stderr, started after a second of work (terminals only)."""

    def __init__(self, method: str) -> None:
        console = stderr()
        self.status = console.status(
            f"searching for explanations ({method}); Ctrl-C returns the best so far"
        )
        self.timer = threading.Timer(1.0, self.status.start)
        self.timer.daemon = True
        if console.is_terminal:
            self.timer.start()

    def stop(self) -> None:
        self.timer.cancel()
        self.status.stop()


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
    default="hitting-set",
    show_default=True,
    help="For --method astar.",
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
    "--cost-model", type=click.Choice(list(COST_MODELS)), default="updates", show_default=True
)
@click.option("--costs", "costs_file", type=input_file, help="TOML/YAML: predicate = cost.")
@click.option(
    "--timeout",
    type=float,
    help="Seconds; on expiry the best explanation so far is returned, exit 3.",
)
@conflict_budget_option
@json_option
@click.option("--markdown", is_flag=True, help="Print Markdown instead of text.")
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
    heuristic: str,
    k: int,
    semantics: str,
    cost_model: str,
    costs_file: str | None,
    timeout: float | None,
    conflict_budget: int,
    as_json: bool,
    markdown: bool,
) -> int:
    """Find the cheapest predicates to reveal so that every foil visibly fails.

    Exit 0 explained, 1 nothing to explain or no explanation, 2 bad input, 3 timeout (or a
    resource limit) before optimality was proven.
    """
    request = ExplainRequest(
        domain=domain,
        problem=problem,
        foils=foils,
        plan=plan,
        lattice=LatticeChoice(abstract, abstract_file, abstract_random, seed, lattice_file),
        user=user,
        method=method,
        heuristic=heuristic if method == "astar" else "",
        k=k,
        semantics=semantics,
        cost_model=cost_model,
        costs_file=costs_file,
        timeout=timeout,
        conflict_budget=conflict_budget,
    )
    holder: list[ExplanationProblem] = []

    def on_interrupt(signum: int, frame: FrameType | None) -> None:
        if not holder:
            raise KeyboardInterrupt
        holder[0].request_stop()

    previous = signal.signal(signal.SIGINT, on_interrupt)
    # the spinner appears only on a terminal, and only once the work has taken a second; off a
    # terminal rich would show nothing, so it is not even imported
    spinner = None if as_json or plain_stream(sys.stderr) else _Spinner(method)
    try:
        report = run_explain(request, holder.append)
    finally:
        if spinner is not None:
            spinner.stop()
        signal.signal(signal.SIGINT, previous)
    if as_json:
        emit_json(explain_json(report))
    elif markdown:
        click.echo(explain_markdown(report), nl=False)
    elif plain_stdout():
        sys.stdout.write(explain_plain(report))
    else:
        stdout().print(explain_text(report))
    return exit_code(report)
