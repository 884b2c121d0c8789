"""`helm-cli foils DOMAIN PROBLEM [--plan PLAN] [ℙ options | --lattice FILE [--level NAME]] ...`"""

from __future__ import annotations

from pathlib import Path

import click

from helm_cli.abstraction.lattice import Lattice
from helm_cli.abstraction.setup import LatticeChoice, build_lattice
from helm_cli.cli.common import (
    ExitCode,
    conflict_budget_option,
    emit_json,
    handle_errors,
    input_file,
    json_option,
    lattice_options_seeded,
    print_error,
    semantics_option,
)
from helm_cli.cli.plan import STATUS_EXIT, planner_option
from helm_cli.compiling.compiled import CompiledTask
from helm_cli.errors import OptionError
from helm_cli.foils.candidates import PlannerOptions
from helm_cli.foils.generate import GENERATORS, NEEDS_ROBOT_PLAN, generate_foils, write_foils
from helm_cli.loading.load import load_task
from helm_cli.loading.plans import Plan, parse_plan_text, read_plan
from helm_cli.outputs import check_writable, make_folder, write_output
from helm_cli.planning.fast_downward import PlannerStatus, find_plan
from helm_cli.planning.output import check_planner_plan
from helm_cli.render.foils import foils_json, foils_text
from helm_cli.render.planning import plan_summary
from helm_cli.semantics.abstract import AbstractChecker
from helm_cli.semantics.validation import Semantics

ROBOT_PLAN_FILE = "robot.plan"
_ROBOT_PLAN_HINT = "give the robot's plan with --plan FILE (e.g. from 'helm-cli plan -o FILE')"
_ROBOT_PLAN_HINTS = {
    PlannerStatus.TIMEOUT: "raise --timeout (0: no limit), or " + _ROBOT_PLAN_HINT,
    PlannerStatus.MEMOUT: "the planner ran out of memory; " + _ROBOT_PLAN_HINT,
    PlannerStatus.UNSOLVABLE: "the problem has no plan, so there is nothing to contrast foils "
    "with; check the problem's goal",
}


def chosen_node(lattice: Lattice, level: str | None, lattice_file: str | None) -> tuple[int, str]:
    """The top of the complete lattice, or a level: the named one, else the most abstract."""
    if lattice.levels is None:
        if level is not None:
            raise OptionError("--level needs --lattice FILE", None, "or drop --level")
        return lattice.top, "top"
    if level is None:
        most = max(lattice.levels, key=lambda lv: lv.unknown.bit_count())  # first among equals
        return most.unknown, most.name
    found = next((lv for lv in lattice.levels if lv.name == level), None)
    if found is None:
        names = ", ".join(lv.name for lv in lattice.levels)
        raise OptionError(f"no level '{level}' in {lattice_file}", None, f"levels: {names}")
    return found.unknown, found.name


@click.command("foils")
@click.argument("domain", type=input_file)
@click.argument("problem", type=input_file)
@click.option("--plan", "plan_file", type=input_file, help="The robot's plan (else: planned).")
@lattice_options_seeded("Seed of the foils (and of ℙ with --abstract-random); default 0.")
@click.option("--level", help="With --lattice: the level foils must be valid in.")
@click.option("-n", "count", type=click.IntRange(min=1), required=True, help="Foils wanted.")
@click.option("--out", "out_dir", required=True, metavar="DIR", help="Output folder (created).")
@click.option(
    "--generator",
    type=click.Choice(list(GENERATORS)),
    default="mixed",
    show_default=True,
    help="perturb the robot's plan, plan in abstract models, or both interleaved.",
)
@planner_option
@click.option(
    "--timeout",
    type=click.FloatRange(min=0),
    default=60.0,
    show_default=True,
    help="Seconds for planning the robot's plan when --plan is not given (exit 3 past it; "
    "0: no limit).",
)
@click.option(
    "--abstract-timeout",
    type=click.FloatRange(min=0),
    default=PlannerOptions.timeout,
    show_default=True,
    help="Seconds per planner run of the abstract-plan generator (0: no limit).",
)
@click.option(
    "--max-candidates", type=click.IntRange(min=1), help="Stop after this many candidates."
)
@semantics_option
@conflict_budget_option
@json_option
@handle_errors
def foils_command(
    domain: str,
    problem: str,
    plan_file: str | None,
    abstract: str | None,
    abstract_file: str | None,
    abstract_random: float | None,
    seed: int | None,
    lattice_file: str | None,
    level: str | None,
    count: int,
    out_dir: str,
    generator: str,
    planner: str,
    timeout: float,
    abstract_timeout: float,
    max_candidates: int | None,
    semantics: str,
    conflict_budget: int,
    as_json: bool,
) -> int:
    """Write N foils: plans invalid in the robot's model and valid in the user's (abstract) one.

    Exit 0 with N foils, 1 with fewer (those found are written), 2 on bad input or a missing
    planner, 3 when making the robot's plan timed out.
    """
    check_writable(out_dir, "folder", "--out")  # before planning and generating, not after
    compiled = CompiledTask(load_task(domain, problem))
    random_seed = seed if abstract_random is not None else None
    choice = LatticeChoice(abstract, abstract_file, abstract_random, random_seed, lattice_file)
    lattice = build_lattice(compiled, choice)
    node, label = chosen_node(lattice, level, lattice_file)
    out = Path(out_dir)
    robot: Plan | None = None
    robot_name: str | None = plan_file
    if plan_file is not None:
        robot = read_plan(plan_file)
    elif generator in NEEDS_ROBOT_PLAN:
        result = find_plan(domain, problem, timeout=timeout or None, planner=planner)
        if not result.solved:
            print_error(
                f"the robot's plan: {plan_summary(result, None, None)}",
                _ROBOT_PLAN_HINTS.get(result.status, _ROBOT_PLAN_HINT),
            )
            return STATUS_EXIT[result.status]
        checked = check_planner_plan(compiled, result)
        make_folder(out)
        robot_path = out / ROBOT_PLAN_FILE
        write_output(robot_path, checked.text())
        robot = parse_plan_text(checked.text(), str(robot_path))
        robot_name = str(robot_path)
    checker = AbstractChecker(compiled, Semantics(semantics), conflict_budget)
    generation = generate_foils(
        compiled,
        robot,
        checker,
        node,
        count,
        seed or 0,
        generator,
        node_label=label,
        planner=PlannerOptions(planner, abstract_timeout or None),  # 0: no limit
        max_candidates=max_candidates,
    )
    paths = write_foils(generation, out)
    if as_json:
        emit_json(
            foils_json(
                generation,
                compiled,
                paths,
                domain=domain,
                problem=problem,
                semantics=semantics,
                robot_plan=robot_name,
            )
        )
    else:
        click.echo(foils_text(generation, paths, out_dir))
    return ExitCode.OK if generation.kept >= count else ExitCode.NEGATIVE
