"""What `helm-cli lattice` computes: ℙ with roles, listed nodes, the validity table and 𝕄_min."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from itertools import islice

from helm_cli.abstraction.consistency import (
    AbstractionResult,
    Foil,
    minimal_abstraction_set,
    validity_table,
)
from helm_cli.abstraction.lattice import Lattice
from helm_cli.abstraction.predicates import PredicateRole, predicate_roles
from helm_cli.compiling.compiled import CompiledTask
from helm_cli.compiling.masks import bits
from helm_cli.semantics.abstract import AbstractChecker, ModelCheck

LIST_LIMIT = 64


@dataclass(frozen=True)
class LatticeReport:
    compiled: CompiledTask
    lattice: Lattice
    roles: tuple[PredicateRole, ...]
    semantics: str
    nodes: tuple[int, ...]  # every node when there are at most LIST_LIMIT, else none
    table_nodes: tuple[int, ...]  # rows of the validity table
    foils: tuple[str, ...]
    table: tuple[tuple[ModelCheck, ...], ...]
    result: AbstractionResult | None

    def node_name(self, node: int) -> str:
        return self.lattice.name_of(node, self.compiled)

    def dropped(self, node: int) -> list[str]:
        return list(self.compiled.predicate_names(node))


def summary_nodes(lattice: Lattice) -> tuple[int, ...]:
    """For a lattice too large to list: the robot's model, the top, and the top minus one; for
    a custom lattice, the robot's model and the maximal levels (only levels are nodes there)."""
    if lattice.levels is not None:
        levels = [level.unknown for level in lattice.levels]
        maximal = [n for n in levels if not any(m != n and n & m == n for m in levels)]
        return tuple(dict.fromkeys((0, *maximal)))
    top = lattice.top
    singles = [top & ~(1 << i) for i in bits(top)]
    return (0, top, *singles)


def lattice_report(
    compiled: CompiledTask, lattice: Lattice, checker: AbstractChecker, foils: Sequence[Foil]
) -> LatticeReport:
    size = lattice.size()
    nodes = tuple(islice(lattice.nodes(), LIST_LIMIT)) if size <= LIST_LIMIT else ()
    table_nodes = nodes or summary_nodes(lattice)
    result = minimal_abstraction_set(lattice, checker, foils) if foils else None
    if result is not None:
        table_nodes = tuple(dict.fromkeys((*table_nodes, *result.minimal)))
    table = validity_table(checker, foils, table_nodes) if foils else []
    return LatticeReport(
        compiled=compiled,
        lattice=lattice,
        roles=predicate_roles(compiled.task, compiled.predicate_names(lattice.predicates)),
        semantics=checker.semantics.value,
        nodes=nodes,
        table_nodes=table_nodes,
        foils=tuple(f.name for f in foils),
        table=tuple(tuple(row) for row in table),
        result=result,
    )
