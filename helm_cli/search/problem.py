"""The search problem every method shares (SEMANTICS.md §4 and §6).

An explanation is a bitmask ``E`` over the domain's predicates. It explains the foils when every
foil is invalid in ``M_{Λ \\ E}`` for every ``Λ`` in 𝕄_min. A *pair* is one (foil, Λ) to refute.

Two facts keep the search cheap. Relevance: a foil's validity depends only on the hidden
predicates that occur in its actions' preconditions or in the goal, so checks are memoised on
``(foil, (Λ \\ E) ∩ rel(foil))`` and most candidate sets hit the cache. And revealing every
relevant predicate always refutes a foil that is invalid in the robot's model, so
``∪ rel`` is an explanation from the start: every method has an incumbent to return on timeout.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from enum import Enum

from helm_cli.abstraction.consistency import Foil
from helm_cli.compiling.masks import bits
from helm_cli.semantics.abstract import AbstractChecker, Verdict


@dataclass(frozen=True)
class Pair:
    foil: int  # index into ExplanationProblem.foils
    model: int  # Λ, a node of 𝕄_min
    relevant: int  # rel_Λ(f): predicates of Λ in the foil's preconditions or the goal


class SearchStatus(Enum):
    OPTIMAL = "optimal"  # proven cheapest (with -k: the k cheapest, in order)
    FEASIBLE = "feasible"  # explains the foils, optimality not proven (timeout, interrupt, greedy)
    UNDECIDED = "undecided"  # a validity check hit its resource limit


@dataclass(frozen=True)
class Explanation:
    mask: int
    predicates: tuple[str, ...]
    cost: float

    @property
    def size(self) -> int:
        return len(self.predicates)


@dataclass(frozen=True)
class SearchResult:
    method: str
    status: SearchStatus
    explanations: tuple[Explanation, ...]  # cheapest first
    lower_bound: float
    checks: int  # validity checks decided (cache misses)
    expanded: int  # method-specific: nodes, hitting sets or greedy rounds
    seconds: float
    message: str = ""

    @property
    def optimal(self) -> bool:
        return self.status is SearchStatus.OPTIMAL


@dataclass
class ExplanationProblem:
    checker: AbstractChecker
    foils: tuple[Foil, ...]
    models: tuple[int, ...]
    costs: dict[int, float]  # predicate bit index → C_p, for every predicate of ℙ
    timeout: float | None = None
    started: float = field(default_factory=time.monotonic)
    stop_requested: bool = False
    undecided: str = ""
    best_cost: float | None = None  # the cheapest explanation found so far (progress display)
    _cache: dict[tuple[int, int], bool] = field(default_factory=dict)
    _decided: int = 0

    def __post_init__(self) -> None:
        compiled = self.checker.compiled
        self.reads = tuple(compiled.reads(foil.actions) for foil in self.foils)
        self.pairs = tuple(
            Pair(i, model, self.reads[i] & model)
            for model in self.models
            for i in range(len(self.foils))
        )
        self.candidates = _or(p.relevant for p in self.pairs)  # predicates worth revealing
        self.candidate_bits = tuple(i for i in bits(self.candidates))
        # per foil, hidden sets proven valid / invalid: by monotonicity (SEMANTICS.md §2) a
        # superset of a valid one is valid and a subset of an invalid one invalid
        self._valid: tuple[list[int], ...] = tuple([] for _ in self.foils)
        self._invalid: tuple[list[int], ...] = tuple([] for _ in self.foils)

    # control ---------------------------------------------------------------------
    def should_stop(self) -> bool:
        if self.stop_requested:
            return True
        # seconds here; the command line's --timeout 0 ("no limit") arrives as None
        return self.timeout is not None and time.monotonic() - self.started > self.timeout

    def request_stop(self) -> None:
        self.stop_requested = True

    def elapsed(self) -> float:
        return time.monotonic() - self.started

    # checks ------------------------------------------------------------------------
    def still_valid(self, pair: Pair, revealed: int) -> bool:
        """Whether the foil stays possible for the user at ``pair.model`` after ``revealed``."""
        hidden = pair.model & ~revealed & self.reads[pair.foil]
        key = (pair.foil, hidden)
        cached = self._cache.get(key)
        if cached is None:
            cached = self._implied(pair.foil, hidden)
        if cached is None:
            check = self.checker.check(self.foils[pair.foil].actions, hidden)
            self._decided += 1
            if check.verdict is Verdict.UNDECIDED:
                self.undecided = check.reason
            elif check.verdict is Verdict.VALID:
                self._valid[pair.foil].append(hidden)
            else:
                self._invalid[pair.foil].append(hidden)
            cached = check.verdict is not Verdict.INVALID  # undecided is never counted as refuted
        self._cache[key] = cached
        return cached

    def _implied(self, foil: int, hidden: int) -> bool | None:
        """The verdict monotonicity gives from checks already decided, if any."""
        if any(hidden & v == v for v in self._valid[foil]):
            return True
        if any(not hidden & ~i for i in self._invalid[foil]):
            return False
        return None

    def unrefuted(self, revealed: int, pairs: Sequence[Pair] | None = None) -> list[Pair]:
        return [
            p for p in (self.pairs if pairs is None else pairs) if self.still_valid(p, revealed)
        ]

    def first_unrefuted(self, revealed: int) -> Pair | None:
        return next((p for p in self.pairs if self.still_valid(p, revealed)), None)

    def explains(self, revealed: int) -> bool:
        return self.first_unrefuted(revealed) is None

    @property
    def checks(self) -> int:
        """Checks the checker decided (answers implied by monotonicity are not counted)."""
        return self._decided

    # costs and results ----------------------------------------------------------
    def cost(self, mask: int) -> float:
        return sum(self.costs[i] for i in bits(mask))

    def explanation(self, mask: int) -> Explanation:
        names = self.checker.compiled.predicate_names(mask)
        return Explanation(mask, names, self.cost(mask))

    def incumbent(self) -> int:
        """Revealing every relevant predicate: always an explanation (see module docstring)."""
        return self.candidates

    def record(self, mask: int) -> None:
        """An explanation was found: the progress display shows the best cost so far."""
        cost = self.cost(mask)
        if self.best_cost is None or cost < self.best_cost:
            self.best_cost = cost

    def unfinished(
        self,
        method: str,
        found: Sequence[int],
        lower_bound: float,
        expanded: int,
        message: str,
        incumbent: int | None = None,
        source: str = "",
    ) -> SearchResult:
        """The result of a search that stopped early: what it found, else its incumbent (given,
        e.g. greedy's explanation, from ``source``), else every relevant predicate."""
        if not found and incumbent is not None:
            found = [incumbent]
            message += f"; returning {source or 'the best explanation found'}"
        elif not found:
            found = [self.incumbent()]
            message += "; returning the set of every relevant predicate"
        return self.result(method, found, False, lower_bound, expanded, message)

    def result(
        self,
        method: str,
        found: Sequence[int],
        optimal: bool,
        lower_bound: float,
        expanded: int,
        message: str = "",
    ) -> SearchResult:
        if self.undecided:
            status = SearchStatus.UNDECIDED
            message = message or f"a validity check was undecided: {self.undecided}"
        else:
            status = SearchStatus.OPTIMAL if optimal else SearchStatus.FEASIBLE
        explanations = sorted(
            (self.explanation(m) for m in found), key=lambda e: (e.cost, e.size, e.predicates)
        )
        return SearchResult(
            method=method,
            status=status,
            explanations=tuple(explanations),
            lower_bound=lower_bound,
            checks=self.checks,
            expanded=expanded,
            seconds=self.elapsed(),
            message=message,
        )


def _or(masks: object) -> int:
    result = 0
    for m in masks:  # type: ignore[attr-defined]
        result |= m
    return result


def is_superset_of_any(mask: int, found: Sequence[int]) -> bool:
    return any(mask & f == f for f in found)
