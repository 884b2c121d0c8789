"""Which user models could have proposed the foils, and the minimal abstraction set 𝕄_min.

A foil valid in the robot's own model cannot be refuted by revealing anything; a foil invalid in
every node cannot have come from any user model in the lattice. Both are reported with their
reason and left out (SEMANTICS.md §3). 𝕄_min is the set of maximal nodes where every remaining
foil is valid; on the complete lattice that is ``{ℙ}`` by monotonicity.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from enum import Enum

from helm_cli.abstraction.lattice import Lattice
from helm_cli.compiling.compiled import GroundAction
from helm_cli.semantics.abstract import AbstractChecker, ModelCheck, Verdict


@dataclass(frozen=True)
class Foil:
    name: str
    actions: tuple[GroundAction, ...]


class FoilStatus(Enum):
    CONSIDERED = "considered"
    VALID_IN_CONCRETE = "valid-in-concrete"
    VALID_IN_NO_NODE = "valid-in-no-node"
    UNDECIDED = "undecided"


@dataclass(frozen=True)
class FoilReport:
    foil: str
    status: FoilStatus
    reason: str = ""


@dataclass(frozen=True)
class AbstractionResult:
    foils: tuple[FoilReport, ...]
    minimal: tuple[int, ...]
    note: str = ""  # why 𝕄_min is empty, or undecided
    undecided: tuple[int, ...] = ()  # nodes that might belong to 𝕄_min: checks were undecided

    @property
    def considered(self) -> tuple[str, ...]:
        return tuple(r.foil for r in self.foils if r.status is FoilStatus.CONSIDERED)


def _concrete_report(foil: Foil, concrete: ModelCheck) -> FoilReport | None:
    if concrete.verdict is Verdict.VALID:
        return FoilReport(
            foil.name,
            FoilStatus.VALID_IN_CONCRETE,
            "valid in the robot's own model: no explanation can refute it",
        )
    if concrete.verdict is Verdict.UNDECIDED:
        return FoilReport(foil.name, FoilStatus.UNDECIDED, concrete.reason)
    return None


def minimal_abstraction_set(
    lattice: Lattice, checker: AbstractChecker, foils: Sequence[Foil]
) -> AbstractionResult:
    reports: list[FoilReport] = []
    kept: list[Foil] = []
    per_level: dict[str, dict[int, ModelCheck]] = {}
    nodes = list(lattice.nodes()) if lattice.levels is not None else [lattice.top]
    for foil in foils:
        concrete = checker.check(foil.actions, 0)
        report = _concrete_report(foil, concrete)
        if report is None:
            checks = {node: checker.check(foil.actions, node) for node in nodes}
            per_level[foil.name] = checks
            if any(c.verdict is Verdict.VALID for c in checks.values()):
                report = FoilReport(foil.name, FoilStatus.CONSIDERED, concrete.reason)
                kept.append(foil)
            elif any(c.verdict is Verdict.UNDECIDED for c in checks.values()):
                first = next(c for c in checks.values() if c.verdict is Verdict.UNDECIDED)
                report = FoilReport(foil.name, FoilStatus.UNDECIDED, first.reason)
            else:
                top = checks[max(checks, key=lambda n: n.bit_count())]
                report = FoilReport(
                    foil.name,
                    FoilStatus.VALID_IN_NO_NODE,
                    f"invalid in every node of the lattice, even the most abstract: {top.reason}",
                )
        reports.append(report)
    if not kept:
        return AbstractionResult(tuple(reports), (), "no foil is left to explain")
    consistent = [
        n for n in nodes if all(per_level[f.name][n].verdict is Verdict.VALID for f in kept)
    ]
    maximal = tuple(n for n in consistent if not any(m != n and n & m == n for m in consistent))
    # a node that may be consistent (no foil proven invalid there) and is not below a consistent
    # node could belong to 𝕄_min: the answer is then undecided, never a guess
    maybe = [
        n
        for n in nodes
        if n not in consistent
        and all(per_level[f.name][n].verdict is not Verdict.INVALID for f in kept)
        and not any(n & m == n for m in consistent)
    ]
    undecided = tuple(n for n in maybe if not any(m != n and n & m == n for m in maybe))
    note = "" if maximal else "no single node of the lattice is consistent with all the foils"
    if undecided:
        note = (
            f"{len(undecided)} node(s) could not be decided within the SAT budget, so 𝕄_min "
            "may be incomplete; raise --conflict-budget (0: no limit)"
        )
    return AbstractionResult(tuple(reports), maximal, note, undecided)


def validity_table(
    checker: AbstractChecker, foils: Sequence[Foil], nodes: Sequence[int]
) -> list[list[ModelCheck]]:
    """``table[i][j]``: foil ``j`` in node ``i``."""
    return [[checker.check(f.actions, node) for f in foils] for node in nodes]
