"""Choosing ℙ, and what each predicate does in the domain (its role)."""

from __future__ import annotations

import math
import random
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from helm_cli.errors import OptionError, SourceLocation
from helm_cli.loading.load import read_text
from helm_cli.loading.task import ActionSchema, Domain, Task, formula_literals


@dataclass(frozen=True)
class PredicateRole:
    """Where a predicate occurs: static predicates only ever come from the initial state."""

    name: str
    arity: int
    static: bool
    preconditions: tuple[str, ...]
    adds: tuple[str, ...]
    deletes: tuple[str, ...]
    in_goal: bool


def _condition_predicates(schema: ActionSchema) -> set[str]:
    """Predicates in the precondition or an effect condition (ADL: SEMANTICS.md §7)."""
    names = {lit.atom.predicate for lit in schema.pre}
    formulas = [schema.condition, *(e.condition for e in schema.effects)]
    for formula in formulas:
        if formula is not None:
            names |= {lit.atom.predicate for lit in formula_literals(formula)}
    return names


def predicate_roles(task: Task, names: Sequence[str]) -> tuple[PredicateRole, ...]:
    domain = task.domain
    goal = {atom[0] for atom, _ in task.problem.goal}
    if task.problem.goal_condition is not None:
        goal |= {lit.atom.predicate for lit in formula_literals(task.problem.goal_condition)}
    roles = []
    for name in names:
        acts = domain.actions.values()
        roles.append(
            PredicateRole(
                name=name,
                arity=domain.predicates[name].arity,
                static=name in task.static_predicates,
                preconditions=tuple(a.name for a in acts if name in _condition_predicates(a)),
                adds=tuple(a.name for a in acts if any(x.predicate == name for x in a.all_adds)),
                deletes=tuple(
                    a.name for a in acts if any(x.predicate == name for x in a.all_deletes)
                ),
                in_goal=name in goal,
            )
        )
    return tuple(roles)


def _unknown(domain: Domain, name: str, location: SourceLocation | None) -> OptionError:
    return OptionError(
        f"unknown predicate '{name}'",
        location,
        f"the domain '{domain.name}' has: {', '.join(domain.predicate_order)}",
    )


def check_names(
    domain: Domain, names: Sequence[str], location: SourceLocation | None = None
) -> tuple[str, ...]:
    out: list[str] = []
    for raw in names:
        name = raw.strip().lower()
        if not name:
            continue
        if name not in domain.predicates:
            raise _unknown(domain, name, location)
        if name not in out:
            out.append(name)
    return tuple(out)


def read_predicate_file(domain: Domain, path: str | Path) -> tuple[str, ...]:
    """One predicate per line; blank lines and ``#`` or ``;`` comments are ignored."""
    out: list[str] = []
    for number, line in enumerate(read_text(path, "predicates").splitlines(), start=1):
        name = line.split("#")[0].split(";")[0].strip().lower()
        if not name:
            continue
        column = line.lower().index(name) + 1
        if name not in domain.predicates:
            raise _unknown(domain, name, SourceLocation(str(path), number, column))
        if name not in out:
            out.append(name)
    if not out:
        raise OptionError(
            "no predicates listed", SourceLocation(str(path)), "write one predicate per line"
        )
    return tuple(out)


def random_predicates(domain: Domain, fraction: float, seed: int) -> tuple[str, ...]:
    """The paper's experiments: a seeded random ``fraction`` of the domain's predicates."""
    if not 0.0 < fraction <= 1.0:
        raise OptionError(f"--abstract-random must be in (0, 1], got {fraction}", None, "e.g. 0.5")
    names = list(domain.predicate_order)
    k = max(1, math.floor(fraction * len(names) + 0.5))
    chosen = set(random.Random(seed).sample(sorted(names), k))
    return tuple(n for n in names if n in chosen)


def choose_abstractable(
    domain: Domain,
    names: str | None = None,
    file: str | None = None,
    fraction: float | None = None,
    seed: int = 0,
) -> tuple[str, ...]:
    """ℙ from exactly one of the three options, else every predicate of the domain."""
    given = [x for x in (names, file, fraction) if x is not None]
    if len(given) > 1:
        raise OptionError(
            "give at most one of --abstract, --abstract-file, --abstract-random",
            None,
            "each of them chooses ℙ; without any, ℙ is every predicate of the domain",
        )
    if names is not None:
        chosen = check_names(domain, names.split(","))
        if not chosen:
            raise OptionError("--abstract lists no predicate", None, "e.g. --abstract p1,p2")
        return chosen
    if file is not None:
        return read_predicate_file(domain, file)
    if fraction is not None:
        return random_predicates(domain, fraction, seed)
    return domain.predicate_order
