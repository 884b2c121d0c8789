"""`helm-cli batch MANIFEST.jsonl`: one explain request per line, one JSON result per line.

Paths in a line are relative to the manifest's folder. A bad line gets its own error result and
does not stop the batch; results come out in input order whatever ``--jobs`` is.
"""

from __future__ import annotations

import json
import sys
from collections.abc import Iterator
from concurrent.futures import ProcessPoolExecutor
from dataclasses import fields
from pathlib import Path
from typing import Any, TextIO

import click
from rich.progress import Progress

from helm_cli.abstraction.setup import LatticeChoice
from helm_cli.cli.common import ExitCode, handle_errors, input_file, stderr
from helm_cli.cli.explain import exit_code
from helm_cli.cli.outputs import check_writable
from helm_cli.errors import HelmError, OptionError, SourceLocation
from helm_cli.explain.request import ExplainRequest, run_explain
from helm_cli.loading.load import read_text
from helm_cli.render.explain import explain_json

_PATHS = ("domain", "problem", "plan", "abstract_file", "lattice", "costs")
_LATTICE = {
    "abstract": "abstract",
    "abstract_file": "abstract_file",
    "abstract_random": "abstract_random",
    "seed": "seed",
    "lattice": "lattice_file",
}
_REQUEST = {f.name for f in fields(ExplainRequest)} - {
    "lattice",
    "costs_file",
    "cost_model",
    "foils",
}


_TYPES: dict[str, tuple[type, ...]] = {
    **dict.fromkeys(
        ("domain", "problem", "plan", "abstract", "abstract_file", "lattice", "user", "method"),
        (str,),
    ),
    **dict.fromkeys(("heuristic", "semantics", "cost_model", "costs"), (str,)),
    **dict.fromkeys(("seed", "k", "conflict_budget"), (int,)),
    **dict.fromkeys(("abstract_random", "timeout"), (int, float)),
    "foils": (list,),
}


def _is(value: object, wanted: tuple[type, ...]) -> bool:
    return not isinstance(value, bool) and isinstance(value, wanted)


_FIELDS_HINT = "fields: " + ", ".join(
    sorted({*_REQUEST, *_LATTICE, "foils", "costs", "cost_model"})
)


def _field_at(text: str, where: SourceLocation | None, key: str) -> SourceLocation | None:
    """The column of ``"key"`` in the line, so that an error points at the field."""
    if where is None:
        return None
    column = text.find(f'"{key}"')
    return SourceLocation(where.file, where.line, column + 1 if column >= 0 else 0)


def parse_line(text: str, base: Path, where: SourceLocation | None = None) -> ExplainRequest:
    """One manifest line; ``where`` (the manifest and the line number) locates its errors."""
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        at = SourceLocation(where.file, where.line, exc.colno) if where else None
        raise OptionError(
            f"not JSON: {exc.msg}", at, 'one JSON object per line, e.g. {"domain": "d.pddl", ...}'
        ) from None
    if not isinstance(data, dict):
        raise OptionError(
            "a manifest line must be a JSON object",
            where,
            'write {"domain": ..., "problem": ..., "foils": [...]} on each line',
        )
    known = set(_REQUEST) | set(_LATTICE) | {"foils", "costs", "cost_model"}
    unknown = sorted(set(data) - known)
    if unknown:
        raise OptionError(
            f"unknown field(s): {', '.join(unknown)}",
            _field_at(text, where, unknown[0]),
            _FIELDS_HINT,
        )
    for key in ("domain", "problem", "foils"):
        if key not in data:
            raise OptionError(
                f"missing field '{key}'",
                where,
                "every line needs domain, problem and foils (a list of plan files)",
            )
    for key, value in data.items():
        wanted = _TYPES.get(key)
        if value is not None and wanted is not None and not _is(value, wanted):
            names = " or ".join(t.__name__ for t in wanted)
            raise OptionError(
                f"field '{key}' must be {names}, got {value!r}",
                _field_at(text, where, key),
                f'e.g. "{key}": {_EXAMPLES.get(key, "...")}',
            )

    def resolve(value: object) -> str:
        return str(base / str(value))

    for key in _PATHS:
        if data.get(key) is not None:
            data[key] = resolve(data[key])
    foils = data.pop("foils")
    if isinstance(foils, str) or not isinstance(foils, list):
        raise OptionError(
            "'foils' must be a list of plan files",
            _field_at(text, where, "foils"),
            'e.g. "foils": ["foil1.plan", "foil2.plan"]',
        )
    lattice = LatticeChoice(
        **{target: data.pop(source) for source, target in _LATTICE.items() if source in data}
    )
    costs = data.pop("costs", None)
    cost_model = data.pop("cost_model", "updates")
    try:
        return ExplainRequest(
            foils=tuple(resolve(f) for f in foils),
            lattice=lattice,
            costs_file=costs,
            cost_model=cost_model,
            **data,
        )
    except TypeError as exc:
        raise OptionError(f"bad field: {exc}", where, _FIELDS_HINT) from None


_EXAMPLES = {
    "foils": '["foil.plan"]',
    "seed": "0",
    "k": "1",
    "conflict_budget": "100000",
    "timeout": "60",
    "abstract_random": "0.5",
}


def run_line(job: tuple[int, str, str, str]) -> dict[str, Any]:
    number, text, base, manifest = job
    where = SourceLocation(manifest, number)
    try:
        request = parse_line(text, Path(base), where)
        report = run_explain(request)
        return {
            "line": number,
            "ok": True,
            "exit_code": int(exit_code(report)),
            "result": explain_json(report),
        }
    except HelmError as error:
        return {
            "line": number,
            "ok": False,
            "exit_code": int(ExitCode.BAD_INPUT),
            "error": {
                "message": error.message,
                "location": str(error.location or where),
                "hint": error.hint,
            },
        }


def _jobs(manifest: str) -> Iterator[tuple[int, str, str, str]]:
    base = str(Path(manifest).resolve().parent)
    for number, line in enumerate(read_text(manifest, "manifest").splitlines(), start=1):
        if line.strip() and not line.lstrip().startswith("#"):
            yield number, line, base, manifest


@click.command("batch")
@click.argument("manifest", type=input_file)
@click.option(
    "--jobs",
    "-j",
    type=click.IntRange(min=1),
    default=1,
    show_default=True,
    help="Parallel worker processes (at least 1).",
)
@click.option("-o", "--output", metavar="FILE", help="Write JSON lines here instead of stdout.")
@handle_errors
def batch_command(manifest: str, jobs: int, output: str | None) -> int:
    """Run explain requests from a JSON-lines manifest; exit 0 if every line explained, else 1."""
    if output is not None:
        check_writable(output, "file", "-o/--output")
    work = list(_jobs(manifest))
    out: TextIO = open(output, "w", encoding="utf-8") if output else sys.stdout  # noqa: SIM115
    console = stderr()
    all_ok = True
    try:
        with Progress(console=console, transient=True, disable=not console.is_terminal) as progress:
            task = progress.add_task("explaining", total=len(work))
            if jobs > 1:
                with ProcessPoolExecutor(max_workers=jobs) as pool:
                    results: Iterator[dict[str, Any]] = pool.map(run_line, work)
                    for result in results:
                        all_ok &= result["exit_code"] == 0
                        out.write(json.dumps(result) + "\n")
                        progress.advance(task)
            else:
                for job in work:
                    result = run_line(job)
                    all_ok &= result["exit_code"] == 0
                    out.write(json.dumps(result) + "\n")
                    out.flush()
                    progress.advance(task)
    finally:
        if output:
            out.close()
    return ExitCode.OK if all_ok else ExitCode.NEGATIVE
