"""Batch manifests: one explain request per JSON line, parsed where the batch is submitted.

Parsing happens on the submitting machine, before any task is shipped: a bad line becomes its
own error result without costing a task, and every path a task will read is made absolute
first. Tasks then read the files by those paths (workers must see the same files; see the
README for why paths are shipped rather than file contents).

A path is relative to the manifest's folder, or starts with ``$NAME`` / ``${NAME}``: then it is
expanded from the submitting environment and, like in a shell, a relative result is relative to
the current directory. ``HELM_BENCHMARKS`` is the usual one: manifests over the IPC files name
them as ``$HELM_BENCHMARKS/rovers/p01.pddl`` and never need copies of them.
"""

from __future__ import annotations

import json
import os
import re
from collections.abc import Mapping
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

from helm_cli.abstraction.setup import LatticeChoice
from helm_cli.errors import HelmError, OptionError, SourceLocation
from helm_cli.explain.request import ExplainRequest
from helm_cli.loading.load import read_text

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
    **dict.fromkeys(("heuristic", "semantics", "cost_model", "costs", "id"), (str,)),
    **dict.fromkeys(("seed", "k", "conflict_budget"), (int,)),
    **dict.fromkeys(("abstract_random", "timeout"), (int, float)),
    "foils": (list,),
}
KNOWN = frozenset(_REQUEST) | set(_LATTICE) | {"foils", "costs", "cost_model", "id"}
_FIELDS_HINT = "fields: " + ", ".join(sorted(KNOWN))
_EXAMPLES = {
    "foils": '["foil.plan"]',
    "seed": "0",
    "k": "1",
    "conflict_budget": "100000",
    "timeout": "60",
    "abstract_random": "0.5",
}
_VARIABLE = re.compile(r"\$(?:\{(\w+)\}|(\w+))")


@dataclass(frozen=True)
class LineError:
    message: str
    location: str | None
    hint: str | None

    @classmethod
    def of(cls, error: HelmError) -> LineError:
        return cls(error.message, str(error.location) if error.location else None, error.hint)


@dataclass(frozen=True)
class ManifestLine:
    """One request line: its number in the file, its optional ``id``, and the parsed request."""

    number: int
    id: str | None
    request: ExplainRequest | None
    error: LineError | None  # exactly one of request and error is set


def _is(value: object, wanted: tuple[type, ...]) -> bool:
    return not isinstance(value, bool) and isinstance(value, wanted)


def expand(value: str, base: Path, environ: Mapping[str, str]) -> str:
    """An absolute path for a manifest path (see the module docstring for the rules)."""
    if not value.startswith("$"):
        return str(base / value)

    def variable(match: re.Match[str]) -> str:
        name = match.group(1) or match.group(2)
        if name not in environ:
            raise OptionError(
                f"environment variable {name} is not set (in path '{value}')",
                None,
                f"set {name}, or give the path relative to the manifest's folder",
            )
        return environ[name]

    return str(Path(_VARIABLE.sub(variable, value)).absolute())


def _field_at(text: str, where: SourceLocation | None, key: str) -> SourceLocation | None:
    """The column of ``"key"`` in the line, so that an error points at the field."""
    if where is None:
        return None
    column = text.find(f'"{key}"')
    return SourceLocation(where.file, where.line, column + 1 if column >= 0 else 0)


def parse_line(
    text: str,
    base: Path,
    environ: Mapping[str, str] | None = None,
    where: SourceLocation | None = None,
) -> ExplainRequest:
    """One manifest line; ``where`` (the manifest and the line number) locates its errors."""
    environ = os.environ if environ is None else environ
    data = _object(text, where)
    data.pop("id", None)

    def expanded(value: str, key: str) -> str:
        try:
            return expand(value, base, environ)
        except OptionError as error:
            error.location = error.location or _field_at(text, where, key)
            raise

    for key in _PATHS:
        if data.get(key) is not None:
            data[key] = expanded(data[key], key)
    foils = data.pop("foils")
    if any(not isinstance(f, str) for f in foils):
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
            foils=tuple(expanded(f, "foils") for f in foils),
            lattice=lattice,
            costs_file=costs,
            cost_model=cost_model,
            **data,
        )
    except TypeError as exc:
        raise OptionError(f"bad field: {exc}", where, _FIELDS_HINT) from None


def _object(text: str, where: SourceLocation | None) -> dict[str, Any]:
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
    unknown = sorted(set(data) - KNOWN)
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
    return data


def _line_id(text: str) -> str | None:
    """The line's ``id`` when it has a readable one, even if the rest of the line is bad."""
    try:
        data = json.loads(text)
    except json.JSONDecodeError:
        return None
    value = data.get("id") if isinstance(data, dict) else None
    return value if isinstance(value, str) else None


def read_manifest(path: str, environ: Mapping[str, str] | None = None) -> tuple[ManifestLine, ...]:
    """Every request line, in order; blank lines and ``#`` comments are skipped."""
    base = Path(path).resolve().parent
    lines = []
    for number, text in enumerate(read_text(path, "manifest").splitlines(), start=1):
        if not text.strip() or text.lstrip().startswith("#"):
            continue
        try:
            request = parse_line(text, base, environ, SourceLocation(path, number))
        except HelmError as error:
            if error.location is None:
                error.location = SourceLocation(path, number)
            lines.append(ManifestLine(number, _line_id(text), None, LineError.of(error)))
        else:
            lines.append(ManifestLine(number, _line_id(text), request, None))
    return tuple(lines)


def request_files(request: ExplainRequest) -> list[str]:
    """The files a task reads, for checking that a remote worker sees them."""
    choice = request.lattice
    named = [request.domain, request.problem, request.plan, request.costs_file]
    named += [choice.abstract_file, choice.lattice_file]
    return [p for p in named if p is not None] + list(request.foils)
