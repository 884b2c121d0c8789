"""Entry points: files in, checked :class:`Task` out."""

from __future__ import annotations

from pathlib import Path

from helm_cli.errors import HelmError, SourceLocation
from helm_cli.loading import normalise, sexpr, structure
from helm_cli.loading.build import DomainBuilder, Locator, build_problem
from helm_cli.loading.parse import parse_domain_text, parse_problem_text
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
) -> tuple[str, Locator]:
    file = str(path)
    text = normalise.run(read_text(path), passes)
    define = structure.define_block(sexpr.read(text), file, kind)
    return text, Locator(file, define)


def _load_domain(
    path: str | Path, allow_nondeterministic: bool = False
) -> tuple[Domain, DomainBuilder]:
    text, locator = _prepare(path, normalise.DOMAIN_PASSES, "domain")
    structure.check_domain_structure(locator.file, locator.define, allow_nondeterministic)
    builder = DomainBuilder(parse_domain_text(text, locator.file), locator)
    return builder.build(), builder


def load_domain(path: str | Path) -> Domain:
    return _load_domain(path)[0]


def load_task(
    domain_path: str | Path, problem_path: str | Path, allow_nondeterministic: bool = False
) -> Task:
    """Load and check a task; ``allow_nondeterministic`` reads helm-cli's own FOND abstractions.

    A FOND action's effects are all-or-nothing: only :class:`AbstractChecker` (which treats such
    an action as uncertain) decides plans in such a task; concrete validation would ignore it.
    """
    domain, builder = _load_domain(domain_path, allow_nondeterministic)
    text, locator = _prepare(problem_path, normalise.PROBLEM_PASSES, "problem")
    structure.check_problem_structure(locator.file, locator.define)
    ast = parse_problem_text(text, locator.file)
    return Task(domain, build_problem(ast, domain, locator, builder.relocated(locator)))
