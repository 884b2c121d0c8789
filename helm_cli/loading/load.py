"""Entry points: files in, checked :class:`Task` out."""

from __future__ import annotations

import warnings
from pathlib import Path

from helm_cli.errors import HelmError, PDDLWarning, SourceLocation
from helm_cli.loading import normalise, quirks, sexpr, structure
from helm_cli.loading.build import DomainBuilder
from helm_cli.loading.locate import Locator
from helm_cli.loading.parse import parse_domain_text, parse_problem_text
from helm_cli.loading.problem_build import build_problem
from helm_cli.loading.task import Domain, Task


def read_text(path: str | Path) -> str:
    try:
        return Path(path).read_text(encoding="utf-8")
    except FileNotFoundError:
        raise HelmError("no such file", SourceLocation(str(path)), "check the path") from None
    except UnicodeDecodeError as exc:
        raise HelmError(
            f"not UTF-8 text (byte {exc.start})", SourceLocation(str(path)), "is this a PDDL file?"
        ) from None
    except OSError as exc:
        raise HelmError(exc.strerror or "cannot read", SourceLocation(str(path))) from None


def _prepare(
    path: str | Path, passes: tuple[normalise.TextPass, ...], kind: str
) -> tuple[str, Locator, Locator]:
    """The text for `pddl`, a locator into it, and one into the user's (lower-cased) text: the
    passes keep the positions of what they do not touch, the quirks are judged on the original."""
    file = str(path)
    original = normalise.lowercase(read_text(path))
    text = normalise.run(original, passes)
    define = structure.define_block(sexpr.read(text), file, kind)
    user = structure.define_block(sexpr.read(original), file, kind)
    return text, Locator(file, define), Locator(file, user)


def _load_domain(
    path: str | Path, allow_nondeterministic: bool = False
) -> tuple[Domain, DomainBuilder, list[quirks.Warning_], set[str]]:
    text, locator, user = _prepare(path, normalise.DOMAIN_PASSES, "domain")
    structure.check_domain_structure(locator.file, user.define, allow_nondeterministic)
    builder = DomainBuilder(parse_domain_text(text, locator.file), locator)
    found = quirks.domain_warnings(locator.file, user.define)
    # a requirement the domain uses without declaring is reported there, not again for the problem
    known = quirks.declared_requirements(user.define) | quirks.used_requirements(user.define)
    return builder.build(), builder, found, known


def load_domain(path: str | Path) -> Domain:
    return _load_domain(path)[0]


def _emit(found: list[quirks.Warning_]) -> None:
    """Each quirk once per load, as a :class:`PDDLWarning` the CLI prints on stderr."""
    for location, message in found:
        warnings.warn(PDDLWarning(message, location), stacklevel=3)


def load_task(
    domain_path: str | Path, problem_path: str | Path, allow_nondeterministic: bool = False
) -> Task:
    """Load and check a task; ``allow_nondeterministic`` reads helm-cli's own FOND abstractions.

    A FOND action's effects are all-or-nothing: only :class:`AbstractChecker` (which treats such
    an action as uncertain) decides plans in such a task; concrete validation would ignore it.
    """
    domain, builder, found, declared = _load_domain(domain_path, allow_nondeterministic)
    text, locator, user = _prepare(problem_path, normalise.PROBLEM_PASSES, "problem")
    structure.check_problem_structure(locator.file, user.define)
    ast = parse_problem_text(text, locator.file)
    problem = build_problem(ast, domain, locator, builder.relocated(locator))
    found += quirks.problem_warnings(locator.file, user.define, declared)
    _emit(found)
    return Task(domain, problem, tuple(found))
