"""`helm-cli abstract DOMAIN PROBLEM (--node P1,P2 | --level NAME) --out DIR`"""

from __future__ import annotations

from pathlib import Path

import click

from helm_cli.abstraction.lattice import read_lattice
from helm_cli.abstraction.predicates import check_names
from helm_cli.abstraction.writer import write_abstract
from helm_cli.cli.common import (
    ExitCode,
    emit_json,
    handle_errors,
    input_file,
    json_option,
    requires,
    semantics_option,
)
from helm_cli.cli.outputs import check_writable, write_output
from helm_cli.cli.progress import ProgressLine
from helm_cli.compiling.compiled import CompiledTask
from helm_cli.errors import OptionError, SourceLocation
from helm_cli.loading.load import load_task
from helm_cli.semantics.validation import Semantics


@click.command("abstract")
@click.argument("domain", type=input_file)
@click.argument("problem", type=input_file)
@click.option("--node", metavar="P1,P2,...", help="The predicates the user does not know (Λ).")
@click.option("--level", help="A level of --lattice instead of --node.")
@click.option(
    "--lattice", "lattice_file", type=input_file, help="Custom lattice TOML (with --level)."
)
@click.option("--out", "out_dir", required=True, metavar="DIR", help="Output folder (created).")
@semantics_option
@json_option
@handle_errors
def abstract_command(
    domain: str,
    problem: str,
    node: str | None,
    level: str | None,
    lattice_file: str | None,
    out_dir: str,
    semantics: str,
    as_json: bool,
) -> int:
    """Write the abstract domain and problem of one lattice node as PDDL.

    Under noop, uncertain actions get FOND effects (oneof (and EFFECTS) (and)); under strict the
    deterministic projection is written.
    """
    if (node is None) == (level is None):
        raise OptionError(
            "give exactly one of --node and --level", None, "e.g. --node have_soil_analysis"
        )
    requires("--lattice", lattice_file, "--level NAME", level is not None)
    check_writable(out_dir, "folder", "--out")
    with ProgressLine() as progress:
        progress.phase(f"loading {domain} and {problem}")
        task = load_task(domain, problem)
    if node is not None:
        hidden = check_names(task.domain, node.split(","))
        label = "node {" + ", ".join(hidden) + "}"
    else:
        if lattice_file is None:
            raise OptionError(
                "--level needs --lattice FILE", None, "name the lattice file that defines the level"
            )
        compiled = CompiledTask(task)
        lattice = read_lattice(lattice_file, task.domain, compiled)
        found = next((lv for lv in lattice.levels or () if lv.name == level), None)
        if found is None:
            names = ", ".join(lv.name for lv in lattice.levels or ())
            raise OptionError(f"no level '{level}' in {lattice_file}", None, f"levels: {names}")
        hidden = compiled.predicate_names(found.unknown)
        label = f"level {level}"
    files = write_abstract(task, hidden, Semantics(semantics), label)
    out = Path(out_dir)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OptionError(
            f"cannot create the folder: {exc.strerror or exc}",
            SourceLocation(out_dir),
            "choose a folder you can write to",
        ) from None
    domain_path, problem_path = out / "domain.pddl", out / "problem.pddl"
    write_output(domain_path, files.domain)
    write_output(problem_path, files.problem)
    if as_json:
        emit_json(
            {
                "schema": "helm-cli/abstract/1",
                "domain": str(domain_path),
                "problem": str(problem_path),
                "unknown": list(hidden),
                "semantics": semantics,
                "uncertain_actions": list(files.uncertain_actions),
            }
        )
    else:
        click.echo(f"wrote {domain_path} and {problem_path}")
        uncertain = ", ".join(files.uncertain_actions) or "none"
        click.echo(
            f"unknown predicates: {', '.join(hidden) or 'none'}; uncertain actions: {uncertain}"
        )
    return ExitCode.OK
