"""`helm-cli abstract DOMAIN PROBLEM (--node P1,P2 | --level NAME | --all) --out DIR`"""

from __future__ import annotations

from pathlib import Path

import click

from helm_cli.abstraction.export import MAX_WRITTEN_NODES, NamedNode, nodes_to_write
from helm_cli.abstraction.lattice import read_lattice
from helm_cli.abstraction.predicates import check_names
from helm_cli.abstraction.setup import LatticeChoice, build_lattice
from helm_cli.abstraction.writer import AbstractFiles, save, write_abstract
from helm_cli.cli.common import (
    ExitCode,
    emit_json,
    handle_errors,
    input_file,
    json_option,
    lattice_options,
    requires,
    semantics_option,
)
from helm_cli.cli.progress import ProgressLine
from helm_cli.compiling.compiled import CompiledTask
from helm_cli.errors import OptionError, SourceLocation
from helm_cli.loading.load import load_task
from helm_cli.loading.task import Task
from helm_cli.outputs import check_writable
from helm_cli.semantics.validation import Semantics


@click.command("abstract")
@click.argument("domain", type=input_file)
@click.argument("problem", type=input_file)
@click.option("--node", metavar="P1,P2,...", help="The predicates the user does not know (Λ).")
@click.option("--level", help="A level of --lattice instead of --node.")
@click.option(
    "--all",
    "all_nodes",
    is_flag=True,
    help="Every level of --lattice, or the top --depth levels of the complete lattice over ℙ, "
    "one folder each.",
)
@click.option(
    "--depth",
    type=click.IntRange(min=1),
    metavar="K",
    help=f"With --all and ℙ options: the top K levels only (at most {MAX_WRITTEN_NODES} nodes).",
)
@lattice_options
@click.option("--out", "out_dir", required=True, metavar="DIR", help="Output folder (created).")
@semantics_option
@json_option
@handle_errors
def abstract_command(
    domain: str,
    problem: str,
    node: str | None,
    level: str | None,
    all_nodes: bool,
    depth: int | None,
    abstract: str | None,
    abstract_file: str | None,
    abstract_random: float | None,
    seed: int | None,
    lattice_file: str | None,
    out_dir: str,
    semantics: str,
    as_json: bool,
) -> int:
    """Write abstract models as PDDL: one node (--node, --level) or a whole lattice (--all).

    Under noop, uncertain actions get FOND effects (oneof (and EFFECTS) (and)); under strict the
    deterministic projection is written.
    """
    space = (abstract, abstract_file, abstract_random, seed)
    if not all_nodes and any(x is not None for x in space):
        raise OptionError(
            "ℙ options (--abstract, --abstract-file, --abstract-random, --seed) go with --all",
            None,
            "for one node, name its predicates with --node",
        )
    if depth is not None and not all_nodes:
        raise OptionError("--depth goes with --all", None, "add --all, or drop --depth")
    if (node is not None) + (level is not None) + all_nodes != 1:
        raise OptionError(
            "give exactly one of --node, --level and --all", None, "e.g. --node have_soil_analysis"
        )
    requires("--lattice", lattice_file, "--level NAME or --all", level is not None or all_nodes)
    check_writable(out_dir, "folder", "--out")
    with ProgressLine() as progress:
        progress.phase(f"loading {domain} and {problem}")
        task = load_task(domain, problem)
    if all_nodes:
        compiled = CompiledTask(task)
        lattice = build_lattice(compiled, LatticeChoice(*space, lattice_file))
        return _write_all(
            task, nodes_to_write(lattice, compiled, depth), semantics, out_dir, as_json
        )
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
    domain_path, problem_path = _save(files, Path(out_dir))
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


def _write_all(
    task: Task, nodes: list[NamedNode], semantics: str, out_dir: str, as_json: bool
) -> int:
    written = []
    for named in nodes:
        files = write_abstract(task, named.unknown, Semantics(semantics), named.label)
        domain_path, problem_path = _save(files, Path(out_dir) / named.folder)
        written.append(
            {
                "name": named.folder,
                "unknown": list(named.unknown),
                "domain": str(domain_path),
                "problem": str(problem_path),
                "uncertain_actions": list(files.uncertain_actions),
            }
        )
    if as_json:
        emit_json(
            {
                "schema": "helm-cli/abstract-all/1",
                "out": out_dir,
                "semantics": semantics,
                "nodes": written,
            }
        )
        return ExitCode.OK
    click.echo(f"wrote {len(written)} nodes under {out_dir}/ (domain.pddl and problem.pddl each)")
    for entry in written:
        unknown = ", ".join(entry["unknown"]) or "none"
        click.echo(f"  {entry['name']}/: unknown {unknown}")
    return ExitCode.OK


def _save(files: AbstractFiles, folder: Path) -> tuple[Path, Path]:
    """``save``, with a failure at the end (disk full, folder removed) as bad input, not a bug."""
    try:
        return save(files, folder)
    except OSError as exc:
        raise OptionError(
            f"cannot write: {exc.strerror or exc}",
            SourceLocation(str(exc.filename or folder)),
            "check the disk space and the folder's permissions",
        ) from None
