"""Lattices of user models: the complete lattice over ℙ, or named expertise levels from TOML.

A node is the bitmask ``Λ`` of predicates the user does not know (SEMANTICS.md §3). The complete
lattice is never materialised: its nodes are the subsets of ℙ, generated on demand. A custom
lattice lists levels; its order is inclusion of ``Λ``. The robot's concrete model (``Λ = ∅``) is
always the bottom, whether or not the file names it.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

from helm_cli.abstraction.predicates import check_names
from helm_cli.compiling.compiled import CompiledTask
from helm_cli.compiling.masks import bits
from helm_cli.errors import OptionError, SourceLocation, locate
from helm_cli.loading.load import read_text
from helm_cli.loading.task import Domain

CONCRETE = "robot"


@dataclass(frozen=True)
class Level:
    name: str
    unknown: int  # Λ: bitmask over the domain's predicates


@dataclass(frozen=True)
class Lattice:
    """``levels`` is None for the complete lattice over ``predicates`` (ℙ)."""

    predicates: int
    levels: tuple[Level, ...] | None = None
    warnings: tuple[str, ...] = ()

    @property
    def complete(self) -> bool:
        return self.levels is None

    @property
    def top(self) -> int:
        return self.predicates

    def size(self) -> int:
        if self.levels is None:
            return 1 << self.predicates.bit_count()
        return len(self.levels)

    def nodes(self) -> Iterator[int]:
        """Every node, most concrete first; the complete lattice's are generated, not stored."""
        if self.levels is not None:
            yield from (level.unknown for level in self.levels)
            return
        singles = [1 << i for i in bits(self.predicates)]
        for size in range(len(singles) + 1):
            yield from _subsets_of_size(singles, size)

    def name_of(self, node: int, compiled: CompiledTask) -> str:
        if self.levels is not None:
            for level in self.levels:
                if level.unknown == node:
                    return level.name
        if not node:
            return CONCRETE
        if node == self.top:
            return "top"
        return "{" + ", ".join(compiled.predicate_names(node)) + "}"

    def hasse_edges(self) -> list[tuple[int, int]]:
        """(lower, upper) pairs with nothing strictly between: the lattice's drawn edges."""
        if self.levels is None:
            raise ValueError("the complete lattice's edges are generated per node")
        nodes = [level.unknown for level in self.levels]
        edges = []
        for low in nodes:
            for high in nodes:
                if low != high and low & high == low:
                    between = any(
                        m not in (low, high) and low & m == low and m & high == m for m in nodes
                    )
                    if not between:
                        edges.append((low, high))
        return edges


def _subsets_of_size(singles: list[int], size: int, start: int = 0, acc: int = 0) -> Iterator[int]:
    if size == 0:
        yield acc
        return
    for i in range(start, len(singles) - size + 1):
        yield from _subsets_of_size(singles, size - 1, i + 1, acc | singles[i])


def complete_lattice(compiled: CompiledTask, names: tuple[str, ...]) -> Lattice:
    return Lattice(compiled.predicate_mask(names))


_TOML_POSITION = re.compile(r"\(at line (\d+), column (\d+)\)")


def read_lattice(path: str | Path, domain: Domain, compiled: CompiledTask) -> Lattice:
    """Read ``[levels.NAME] unknown = [...]`` tables; check them; derive ℙ and the warnings."""
    file = str(path)
    text = read_text(path, "lattice")
    import tomllib  # only when a file is given

    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        match = _TOML_POSITION.search(str(exc))
        location = (
            SourceLocation(file, int(match[1]), int(match[2])) if match else SourceLocation(file)
        )
        message = _TOML_POSITION.sub("", str(exc)).strip()
        raise OptionError(
            f"invalid TOML: {message}", location, "levels are [levels.NAME] tables"
        ) from None
    levels_table = data.get("levels")
    if not isinstance(levels_table, dict) or not levels_table:
        raise OptionError(
            "no expertise levels defined",
            SourceLocation(file, 1, 1),
            'add e.g. [levels.operator] with unknown = ["predicate", ...]',
        )
    levels: list[Level] = []
    seen: dict[int, str] = {}
    warnings: list[str] = []
    for name, body in levels_table.items():
        location = locate(text, file, f"[levels.{name}]")
        if not isinstance(body, dict) or not isinstance(body.get("unknown"), list):
            raise OptionError(
                f"level '{name}' needs a list 'unknown = [...]'",
                location,
                "list the predicates this level does not know",
            )
        for raw in body["unknown"]:
            if not isinstance(raw, str) or raw.lower() not in domain.predicates:
                quoted = locate(text, file, f'"{raw}"')
                where = quoted if quoted.line else locate(text, file, f"'{raw}'")
                check_names(domain, [str(raw)], where)
        mask = compiled.predicate_mask(check_names(domain, body["unknown"]))
        if name == CONCRETE and mask:
            raise OptionError(
                f"level name '{CONCRETE}' is reserved for the robot's own model",
                location,
                "rename the level; the robot's model (nothing unknown) is always in the lattice",
            )
        if mask in seen:
            warnings.append(f"levels '{seen[mask]}' and '{name}' are the same model")
            continue
        seen[mask] = name
        levels.append(Level(str(name), mask))
    if 0 not in seen:
        levels.append(Level(CONCRETE, 0))
    levels.sort(key=lambda level: (level.unknown.bit_count(), level.name))
    masks = {level.unknown for level in levels}
    for level in levels:
        missing = [
            compiled.predicates[i]
            for i in range(level.unknown.bit_length())
            if level.unknown >> i & 1 and (level.unknown & ~(1 << i)) not in masks
        ]
        if missing:
            learning = missing[0] if len(missing) == 1 else "any one of " + ", ".join(missing)
            warnings.append(
                f"not proposition-conserving: no level is one step more concrete than "
                f"'{level.name}' by learning {learning}"
            )
    union = 0
    for level in levels:
        union |= level.unknown
    return Lattice(union, tuple(levels), tuple(warnings))
