"""Which user models could have proposed the foils, and the minimal abstraction set 𝕄_min.

A foil valid in the robot's own model cannot be refuted by revealing anything; a foil invalid in
every node cannot have come from any user model in the lattice. Both are reported with their
reason and left out (SEMANTICS.md §3). 𝕄_min is the set of maximal nodes where every remaining
foil is valid; on the complete lattice that is ``{ℙ}`` by monotonicity.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from enum import Enum
from functools import cached_property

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
    INVALID_FOR_USER = "invalid-for-user"  # --user LEVEL: that user already sees it fail
    UNDECIDED = "undecided"


@dataclass(frozen=True)
class FoilReport:
    """What became of one foil; ``why`` may be a function, as in :class:`ModelCheck` (the words
    for a foil's failure in the robot's model cost a pass over it, and a search never reads
    them)."""

    foil: str
    status: FoilStatus
    why: str | Callable[[], str] = field(default="", compare=False)

    @cached_property
    def reason(self) -> str:
        return self.why if isinstance(self.why, str) else self.why()

    def __reduce__(self) -> tuple[type[FoilReport], tuple[str, FoilStatus, str]]:
        return (FoilReport, (self.foil, self.status, self.reason))


@dataclass(frozen=True)
class AbstractionResult:
    """``warned`` may be a function, as :class:`ModelCheck`'s ``why``: the warnings (e.g. a
    foil that looks like it is for another problem) cost a pass over every foil, and a search
    never reads them."""

    foils: tuple[FoilReport, ...]
    minimal: tuple[int, ...]
    note: str = ""  # why 𝕄_min is empty, or undecided
    undecided: tuple[int, ...] = ()  # nodes that might belong to 𝕄_min: checks were undecided
    warned: tuple[str, ...] | Callable[[], tuple[str, ...]] = field(default=(), compare=False)

    @cached_property
    def warnings(self) -> tuple[str, ...]:
        return self.warned if isinstance(self.warned, tuple) else self.warned()

    @property
    def considered(self) -> tuple[str, ...]:
        return tuple(r.foil for r in self.foils if r.status is FoilStatus.CONSIDERED)

    def __reduce__(self) -> tuple[type[AbstractionResult], tuple[object, ...]]:
        """Pickled (to a worker process) with its warnings made."""
        return (
            AbstractionResult,
            (self.foils, self.minimal, self.note, self.undecided, self.warnings),
        )


def _words(check: ModelCheck) -> Callable[[], str]:
    return lambda: check.reason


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


def foreign_foil_warning(checker: AbstractChecker, foil: Foil) -> str:
    """A warning when most of the foil's steps cannot apply in the robot's model whatever came
    before them: a precondition over a static predicate (the map, the types of things) is false
    in the initial state. Foils for the right problem rarely do that more than once; a foil
    written for another problem of the domain does it nearly everywhere, and explains nothing."""
    compiled = checker.compiled
    static = compiled.atoms_of(compiled.predicate_mask(compiled.task.static_predicates))
    false, true = static & ~compiled.init, static & compiled.init
    impossible = [
        (index, a)
        for index, a in enumerate(foil.actions, start=1)
        if not a.equalities_hold or a.pre_pos & false or a.pre_neg & true
    ]
    if len(foil.actions) < 2 or 2 * len(impossible) <= len(foil.actions):
        return ""
    index, first = impossible[0]
    return (
        f"{foil.name}: {len(impossible)} of its {len(foil.actions)} steps can never apply in "
        f"the robot's model (the first is step {index} {first.text()}, whose fixed facts do not "
        "hold in this problem); is this foil for another problem?"
    )


def minimal_abstraction_set(
    lattice: Lattice, checker: AbstractChecker, foils: Sequence[Foil], user: str | None = None
) -> AbstractionResult:
    """𝕄_min of the lattice; with ``user`` (a one-level lattice, ``--user LEVEL``), a foil
    invalid at that level is reported as already failing for that user."""
    given = tuple(foils)

    def warnings() -> tuple[str, ...]:
        return tuple(w for w in (foreign_foil_warning(checker, f) for f in given) if w)

    reports: list[FoilReport] = []
    kept: list[Foil] = []
    per_level: dict[str, dict[int, ModelCheck]] = {}
    nodes = list(lattice.nodes()) if lattice.levels is not None else [lattice.top]
    for foil in given:
        concrete = checker.check(foil.actions, 0)
        report = _concrete_report(foil, concrete)
        if report is None:
            checks = {node: checker.check(foil.actions, node) for node in nodes}
            per_level[foil.name] = checks
            if any(c.verdict is Verdict.VALID for c in checks.values()):
                report = FoilReport(foil.name, FoilStatus.CONSIDERED, _words(concrete))
                kept.append(foil)
            elif any(c.verdict is Verdict.UNDECIDED for c in checks.values()):
                first = next(c for c in checks.values() if c.verdict is Verdict.UNDECIDED)
                report = FoilReport(foil.name, FoilStatus.UNDECIDED, first.reason)
            elif user is not None:
                check = next(iter(checks.values()))
                report = FoilReport(
                    foil.name,
                    FoilStatus.INVALID_FOR_USER,
                    f"already fails for {user}: {check.reason}",
                )
            else:
                top = checks[max(checks, key=lambda n: n.bit_count())]
                report = FoilReport(
                    foil.name,
                    FoilStatus.VALID_IN_NO_NODE,
                    f"invalid in every node of the lattice, even the most abstract: {top.reason}",
                )
        reports.append(report)
    if not kept:
        note = "no foil is left to explain"
        if user is not None and any(r.status is FoilStatus.INVALID_FOR_USER for r in reports):
            note = f"{user} already sees every foil fail"
        return AbstractionResult(tuple(reports), (), note, warned=warnings)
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
    return AbstractionResult(tuple(reports), maximal, note, undecided, warnings)


def validity_table(
    checker: AbstractChecker, foils: Sequence[Foil], nodes: Sequence[int]
) -> list[list[ModelCheck]]:
    """``table[i][j]``: foil ``j`` in node ``i``."""
    return [[checker.check(f.actions, node) for f in foils] for node in nodes]
