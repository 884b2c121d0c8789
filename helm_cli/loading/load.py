"""Entry points: files in, checked :class:`Task` out."""

from __future__ import annotations

import warnings
from typing import TYPE_CHECKING

from helm_cli.errors import HelmError, PDDLWarning, SourceLocation
from helm_cli.loading import task_cache
from helm_cli.loading.task import Domain, Task

# the kind of file → (what starts a comment, the hint for bytes that are not UTF-8)
_TEXT_KINDS: dict[str, tuple[str, str]] = {
    "PDDL": (
        ";",
        "PDDL is read as UTF-8 (ASCII is fine); other bytes may only appear in ';' comments",
    ),
    "plan": (
        ";",
        "a plan file is UTF-8 text, one (action arg ...) per line; other bytes may only appear "
        "in ';' comments",
    ),
    "manifest": ("", "a manifest is UTF-8 JSON, one object per line; save it as UTF-8"),
    "lattice": ("#", "a lattice file is UTF-8 TOML; other bytes may only appear in '#' comments"),
    "costs": ("#", "a cost file is UTF-8 TOML or YAML; save it as UTF-8"),
    "predicates": ("#;", "a predicate list is UTF-8 text, one predicate name per line"),
}

if TYPE_CHECKING:
    from pathlib import Path

    from helm_cli.loading.build import DomainBuilder
    from helm_cli.loading.locate import Locator
    from helm_cli.loading.normalise import TextPass
    from helm_cli.loading.quirks import Warning_

# The checking modules (and through them `pddl` and lark) are imported on first use: a task
# from the task cache needs none of them.


def read_text(path: str | Path, kind: str = "PDDL") -> str:
    """A text file as ``kind`` (PDDL, plan, manifest, lattice, costs, predicates) is read.

    Bytes that are not UTF-8 are reported by line and column, unless they sit in a comment
    (where editors in other encodings often leave them): there they are replaced and ignored.
    """
    file = str(path)
    try:
        with open(path, "rb") as f:  # not Path.read_bytes: it costs more per plan
            data = f.read()
    except FileNotFoundError:
        raise HelmError("no such file", SourceLocation(file), "check the path") from None
    except IsADirectoryError:
        raise HelmError(
            "is a folder, not a file", SourceLocation(file), "give the path of a file in it"
        ) from None
    except OSError as exc:
        raise HelmError(
            exc.strerror or "cannot read", SourceLocation(file), "check the file's permissions"
        ) from None
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        return _decode_with_comments(data, file, kind)


def _decode_with_comments(data: bytes, file: str, kind: str) -> str:
    comments, hint = _TEXT_KINDS.get(kind, _TEXT_KINDS["PDDL"])
    out: list[str] = []
    for number, line in enumerate(data.split(b"\n"), start=1):
        try:
            out.append(line.decode("utf-8"))
            continue
        except UnicodeDecodeError as exc:
            bad = exc.start
        # comment characters are ASCII, so a byte search cannot hit the middle of a character
        starts = [i for i in (line.find(c.encode()) for c in comments) if i >= 0]
        comment = min(starts) if starts else -1
        if 0 <= comment < bad:
            code = line[:comment].decode("utf-8")  # valid: the first bad byte comes later
            out.append(code + line[comment:].decode("utf-8", errors="replace"))
            continue
        column = len(line[:bad].decode("utf-8")) + 1
        raise HelmError(
            f"byte 0x{line[bad]:02x} is not UTF-8 text",
            SourceLocation(file, number, column),
            hint,
        )
    return "\n".join(out)


def _prepare(
    path: str | Path, passes: tuple[TextPass, ...], kind: str, raw: str | None = None
) -> tuple[str, Locator, Locator]:
    """The text for `pddl`, a locator into it, and one into the user's (lower-cased) text: the
    passes keep the positions of what they do not touch, the quirks are judged on the original."""
    from helm_cli.loading import normalise, sexpr, structure
    from helm_cli.loading.locate import Locator

    file = str(path)
    original = normalise.lowercase(read_text(path) if raw is None else raw)
    text = normalise_text(original, passes)
    define = structure.define_block(sexpr.read(text), file, kind)
    user = structure.define_block(sexpr.read(original), file, kind)
    return text, Locator(file, define), Locator(file, user)


def normalise_text(text: str, passes: tuple[TextPass, ...]) -> str:
    from helm_cli.loading import normalise

    return normalise.run(text, passes)


def _load_domain(
    path: str | Path, allow_nondeterministic: bool = False, raw: str | None = None
) -> tuple[Domain, DomainBuilder, list[Warning_], set[str]]:
    from helm_cli.loading import normalise, quirks, structure
    from helm_cli.loading.build import DomainBuilder
    from helm_cli.loading.parse import parse_domain_text

    text, locator, user = _prepare(path, normalise.DOMAIN_PASSES, "domain", raw)
    structure.check_domain_structure(locator.file, user.define, allow_nondeterministic)
    builder = DomainBuilder(parse_domain_text(text, locator.file), locator)
    found = quirks.domain_warnings(locator.file, user.define)
    # a requirement the domain uses without declaring is reported there, not again for the problem
    known = quirks.declared_requirements(user.define) | quirks.used_requirements(user.define)
    return builder.build(), builder, found, known


def load_domain(path: str | Path) -> Domain:
    return _load_domain(path)[0]


def _emit(found: tuple[Warning_, ...] | list[Warning_]) -> None:
    """Each quirk once per load, as a :class:`PDDLWarning` the CLI prints on stderr."""
    for location, message in found:
        warnings.warn(PDDLWarning(message, location), stacklevel=3)


def load_task(
    domain_path: str | Path, problem_path: str | Path, allow_nondeterministic: bool = False
) -> Task:
    """Load and check a task; ``allow_nondeterministic`` reads helm-cli's own FOND abstractions.

    A FOND action's effects are all-or-nothing: only :class:`AbstractChecker` (which treats such
    an action as uncertain) decides plans in such a task; concrete validation would ignore it.
    A task's warnings are kept in it (and so in the task cache): a cached load warns the same.
    """
    try:
        texts = read_text(domain_path), read_text(problem_path)
        key = task_cache.key(
            str(domain_path), texts[0], str(problem_path), texts[1], allow_nondeterministic
        )
    except (HelmError, OSError):  # report unreadable files in the usual order, uncached
        task = _load_task(domain_path, problem_path, allow_nondeterministic)
    else:
        cached = task_cache.get(key)
        if cached is not None:
            task = cached
        else:
            task = _load_task(domain_path, problem_path, allow_nondeterministic, texts)
            task_cache.put(key, task)
    _emit(task.warnings)
    return task


def _load_task(
    domain_path: str | Path,
    problem_path: str | Path,
    allow_nondeterministic: bool,
    texts: tuple[str, str] | tuple[None, None] = (None, None),
) -> Task:
    from helm_cli.loading import normalise, quirks, structure
    from helm_cli.loading.parse import parse_problem_text
    from helm_cli.loading.problem_build import build_problem

    domain, builder, found, declared = _load_domain(domain_path, allow_nondeterministic, texts[0])
    text, locator, user = _prepare(problem_path, normalise.PROBLEM_PASSES, "problem", texts[1])
    structure.check_problem_structure(locator.file, user.define)
    ast = parse_problem_text(text, locator.file)
    problem = build_problem(ast, domain, locator, builder.relocated(locator))
    found += quirks.problem_warnings(locator.file, user.define, declared)
    return Task(domain, problem, tuple(found))
