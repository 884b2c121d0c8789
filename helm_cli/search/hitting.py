"""Minimum-weight hitting sets for ``ihs``: RC2 (weighted MaxSAT, `python-sat`) in general, an
exact branch and bound when there are few candidate predicates.

Both keep the same two kinds of constraint: *cores* (every set must hit each) and *blocked* sets
(an explanation already found: no set may contain one). RC2 costs about 0.1-0.2 ms to set up and
call on even the smallest instance (it builds a solver, totalizers and a ``namedtuple`` type),
which was a tenth of a whole ``ihs`` run on the paper's Sokoban rows (three predicates). Up to
``SMALL`` candidates the branch and bound answers in microseconds (and, enumerating ten sets over
200 random instances of eight, at worst 1.2 ms against RC2's 5.4 ms); above, a dense instance can
make it several times slower than RC2. A property test checks that both find the minimum weight
a brute force finds.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Protocol

from helm_cli.compiling.masks import bits

SMALL = 8  # candidate predicates up to which the branch and bound is used (2^8 sets at most)


class HittingSets(Protocol):
    def add_core(self, core: int) -> None: ...

    def block(self, found: int) -> None: ...

    def cheapest(self) -> int | None:
        """A minimum-weight set hitting every core and containing no blocked set (``None``:
        none exists)."""
        ...

    def close(self) -> None: ...


class BranchAndBound:
    """Depth first over the first core not yet hit, its members cheapest first; each member
    tried is excluded from the later branches, so no set is visited twice."""

    def __init__(self, weights: dict[int, int], cores: Sequence[int]) -> None:
        self.weights = weights
        self.candidates = sum(1 << b for b in weights)
        self.cores = [c & self.candidates for c in cores]  # as RC2 sees them
        self.blocked: list[int] = []

    def add_core(self, core: int) -> None:
        self.cores.append(core & self.candidates)

    def block(self, found: int) -> None:
        self.blocked.append(found)

    def cheapest(self) -> int | None:
        best: list[float | int] = [math.inf, -1]  # weight, set
        weights, cores, blocked = self.weights, self.cores, self.blocked

        def search(chosen: int, weight: int, excluded: int) -> None:
            if weight >= best[0] or any(not b & ~chosen for b in blocked):
                return
            unhit = next((c for c in cores if not c & chosen), None)
            if unhit is None:
                best[0], best[1] = weight, chosen
                return
            for b in sorted(bits(unhit & ~excluded), key=lambda b: (weights[b], b)):
                search(chosen | 1 << b, weight + weights[b], excluded)
                excluded |= 1 << b

        search(0, 0, 0)
        return None if best[1] == -1 else int(best[1])

    def close(self) -> None:
        pass


class MaxSat:
    """RC2 over one soft clause ``¬p`` per candidate, weighted, and the cores and blocks as hard
    clauses; incremental, so each call resumes from the last."""

    def __init__(self, weights: dict[int, int], cores: Sequence[int]) -> None:
        from pysat.examples.rc2 import RC2
        from pysat.formula import WCNF

        self.var = {b: i + 1 for i, b in enumerate(sorted(weights))}
        self.bit_of = {v: b for b, v in self.var.items()}
        formula = WCNF()
        for b, v in self.var.items():
            formula.append([-v], weight=weights[b])
        for core in cores:
            formula.append(self._clause(core, 1))
        self.solver = RC2(formula)

    def _clause(self, mask: int, sign: int) -> list[int]:
        return [sign * self.var[b] for b in bits(mask) if b in self.var]

    def add_core(self, core: int) -> None:
        self.solver.add_clause(self._clause(core, 1))

    def block(self, found: int) -> None:
        self.solver.add_clause(self._clause(found, -1))

    def cheapest(self) -> int | None:
        model = self.solver.compute()
        if model is None:
            return None
        return sum(1 << self.bit_of[lit] for lit in model if lit > 0 and lit in self.bit_of)

    def close(self) -> None:
        self.solver.delete()


def hitting_sets(weights: dict[int, int], cores: Sequence[int], small: int = SMALL) -> HittingSets:
    """The solver for these candidates (``weights``: bit → positive integer weight) and
    initial cores."""
    if len(weights) <= small:
        return BranchAndBound(weights, cores)
    return MaxSat(weights, cores)
