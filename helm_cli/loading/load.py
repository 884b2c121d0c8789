"""Entry points: files in, checked :class:`Task` out."""

from __future__ import annotations

from typing import TYPE_CHECKING

from helm_cli.errors import HelmError, SourceLocation
from helm_cli.loading import task_cache
from helm_cli.loading.task import Domain, Task

if TYPE_CHECKING:
    from pathlib import Path

    from helm_cli.loading.build import DomainBuilder, Locator
    from helm_cli.loading.normalise import TextPass

# The checking modules (and through them `pddl` and lark) are imported on first use: a task
# from the task cache needs none of them.


def read_text(path: str | Path) -> str:
    try:
        with open(path, encoding="utf-8") as f:  # not Path.read_text: 2x the time per plan
            return f.read()
    except FileNotFoundError:
        raise HelmError("no such file", SourceLocation(str(path)), "check the path") from None
    except UnicodeDecodeError as exc:
        raise HelmError(
            f"not UTF-8 text (byte {exc.start})", SourceLocation(str(path)), "is this a PDDL file?"
        ) from None
    except OSError as exc:
        raise HelmError(exc.strerror or "cannot read", SourceLocation(str(path))) from None


def _prepare(
    path: str | Path, passes: tuple[TextPass, ...], kind: str, raw: str | None = None
) -> tuple[str, Locator]:
    from helm_cli.loading import sexpr, structure
    from helm_cli.loading.build import Locator

    file = str(path)
    text = normalise_text(read_text(path) if raw is None else raw, passes)
    define = structure.define_block(sexpr.read(text), file, kind)
    return text, Locator(file, define)


def normalise_text(text: str, passes: tuple[TextPass, ...]) -> str:
    from helm_cli.loading import normalise

    return normalise.run(text, passes)


def _load_domain(
    path: str | Path, allow_nondeterministic: bool = False, raw: str | None = None
) -> tuple[Domain, DomainBuilder]:
    from helm_cli.loading import normalise, structure
    from helm_cli.loading.build import DomainBuilder
    from helm_cli.loading.parse import parse_domain_text

    text, locator = _prepare(path, normalise.DOMAIN_PASSES, "domain", raw)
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
    try:
        texts = read_text(domain_path), read_text(problem_path)
        key = task_cache.key(
            str(domain_path), texts[0], str(problem_path), texts[1], allow_nondeterministic
        )
    except (HelmError, OSError):  # report unreadable files in the usual order, uncached
        return _load_task(domain_path, problem_path, allow_nondeterministic)
    cached = task_cache.get(key)
    if cached is not None:
        return cached
    task = _load_task(domain_path, problem_path, allow_nondeterministic, texts)
    task_cache.put(key, task)
    return task


def _load_task(
    domain_path: str | Path,
    problem_path: str | Path,
    allow_nondeterministic: bool,
    texts: tuple[str, str] | tuple[None, None] = (None, None),
) -> Task:
    from helm_cli.loading import normalise, structure
    from helm_cli.loading.build import build_problem
    from helm_cli.loading.parse import parse_problem_text

    domain, builder = _load_domain(domain_path, allow_nondeterministic, texts[0])
    text, locator = _prepare(problem_path, normalise.PROBLEM_PASSES, "problem", texts[1])
    structure.check_problem_structure(locator.file, locator.define)
    ast = parse_problem_text(text, locator.file)
    return Task(domain, build_problem(ast, domain, locator, builder.relocated(locator)))
