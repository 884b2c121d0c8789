"""Which lattice nodes `helm-cli abstract --all` writes, and the folder each one gets.

A custom lattice writes every level (the robot's own model included, as ``robot``). The complete
lattice has ``2^|ℙ|`` nodes, so it writes its top ``depth`` levels only (the top, then every node
one predicate more concrete, ...), and refuses up front, with the count, when that would be more
than :data:`MAX_WRITTEN_NODES` folders: a user asking for 2^20 folders almost surely mistyped.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from itertools import combinations
from math import comb

from helm_cli.abstraction.lattice import CONCRETE, Lattice
from helm_cli.compiling.compiled import CompiledTask
from helm_cli.errors import OptionError

MAX_WRITTEN_NODES = 256
TOP = "top"
_SAFE_FOLDER = re.compile(r"^[A-Za-z0-9_][A-Za-z0-9_.+-]*$")


@dataclass(frozen=True)
class NamedNode:
    folder: str  # a single safe path component
    unknown: tuple[str, ...]  # Λ, in the domain's predicate order
    label: str  # how the written files' header comment names the node


def top_levels_count(predicates: int, depth: int) -> int:
    """Nodes in the top ``depth`` levels of the complete lattice over ``predicates`` predicates."""
    return sum(comb(predicates, revealed) for revealed in range(min(depth, predicates + 1)))


def nodes_to_write(lattice: Lattice, compiled: CompiledTask, depth: int | None) -> list[NamedNode]:
    if lattice.levels is not None:
        if depth is not None:
            raise OptionError(
                "--depth applies to the complete lattice, not to --lattice levels",
                None,
                "drop --depth: --all --lattice FILE writes every level",
            )
        nodes = []
        for level in lattice.levels:
            if not _SAFE_FOLDER.match(level.name):
                raise OptionError(
                    f"level name '{level.name}' cannot be a folder name",
                    None,
                    "use letters, digits, '_', '-', '.' and '+' in level names",
                )
            nodes.append(
                NamedNode(
                    level.name, compiled.predicate_names(level.unknown), f"level {level.name}"
                )
            )
        return nodes
    names = compiled.predicate_names(lattice.predicates)
    levels = len(names) + 1 if depth is None else depth
    count = top_levels_count(len(names), levels)
    if count > MAX_WRITTEN_NODES:
        asked = "every level" if depth is None else f"the top {depth} levels"
        raise OptionError(
            f"--all would write {count} nodes ({asked} of the complete lattice over "
            f"{len(names)} predicates); helm-cli writes at most {MAX_WRITTEN_NODES}",
            None,
            "lower --depth K (K=2: the top and each node one predicate more concrete), "
            "or narrow ℙ with --abstract",
        )
    nodes = []
    for revealed in range(min(levels, len(names) + 1)):
        for shown in combinations(names, revealed):
            unknown = tuple(n for n in names if n not in shown)
            folder = _folder(names, shown)
            nodes.append(NamedNode(folder, unknown, f"node {folder}"))
    return nodes


def _folder(names: tuple[str, ...], shown: tuple[str, ...]) -> str:
    """``top``, ``top-minus-a+b`` (PDDL names never contain '+'), or ``robot`` for Λ = ∅."""
    if not shown:
        return TOP
    if len(shown) == len(names):
        return CONCRETE
    return f"{TOP}-minus-" + "+".join(shown)
