"""`helm-cli plan DOMAIN PROBLEM [--planner NAME] [--optimal] [--timeout S] [-o FILE]`"""

from __future__ import annotations

import click

from helm_cli.cli.common import ExitCode, emit_json, handle_errors, input_file, json_option
from helm_cli.compiling.compiled import CompiledTask
from helm_cli.loading.load import load_task
from helm_cli.outputs import check_writable, write_output
from helm_cli.planning.fast_downward import DEFAULT_PLANNER, PlannerStatus, find_plan
from helm_cli.planning.output import check_planner_plan
from helm_cli.render.planning import plan_json, plan_summary

STATUS_EXIT = {
    PlannerStatus.SOLVED: ExitCode.OK,
    PlannerStatus.SOLVED_OPTIMALLY: ExitCode.OK,
    PlannerStatus.UNSOLVABLE: ExitCode.NEGATIVE,
    PlannerStatus.NOT_FOUND: ExitCode.NEGATIVE,
    PlannerStatus.UNSUPPORTED: ExitCode.NEGATIVE,
    PlannerStatus.ERROR: ExitCode.NEGATIVE,
    PlannerStatus.TIMEOUT: ExitCode.TIMEOUT,
    PlannerStatus.MEMOUT: ExitCode.TIMEOUT,
}

planner_option = click.option(
    "--planner",
    default=DEFAULT_PLANNER,
    show_default=True,
    help="unified-planning engine (fast-downward: lama-first; fast-downward-opt: A* + LM-cut).",
)


@click.command("plan")
@click.argument("domain", type=input_file)
@click.argument("problem", type=input_file)
@planner_option
@click.option("--optimal", is_flag=True, help="An optimal configuration (A* with LM-cut).")
@click.option(
    "--timeout",
    type=click.FloatRange(min=0),
    help="Seconds the planner's process may run (exit 3 when it runs out; 0: no limit).",
)
@click.option("-o", "--output", metavar="FILE", help="Write the plan here (else stdout).")
@json_option
@handle_errors
def plan_command(
    domain: str,
    problem: str,
    planner: str,
    optimal: bool,
    timeout: float | None,
    output: str | None,
    as_json: bool,
) -> int:
    """The robot's plan, from Fast Downward in a separate process (the planners extra).

    The plan is validated by helm-cli before it is written. Exit 0 with a plan, 1 when the
    planner found none (its status is printed), 2 on bad input or a missing planner, 3 on timeout.
    """
    if output is not None:
        check_writable(output, "file", "-o/--output")  # before the planner runs, not after
    compiled = CompiledTask(load_task(domain, problem))  # our checks and messages come first
    result = find_plan(domain, problem, optimal=optimal, timeout=timeout or None, planner=planner)
    checked = check_planner_plan(compiled, result) if result.solved else None
    if checked is not None and output is not None:
        write_output(output, checked.text())
    if as_json:
        emit_json(plan_json(domain, problem, result, checked, output))
    elif checked is not None and output is None:
        click.echo(checked.text(), nl=False)
        click.echo(plan_summary(result, checked, None), err=True)
    else:
        click.echo(plan_summary(result, checked, output), err=checked is None)
    return STATUS_EXIT[result.status]
