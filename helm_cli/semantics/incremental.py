"""One SAT formula per plan for every model of a scope, decided under assumptions (§2, noop).

A search checks the same foil in many models ``M_Λ``, and on long plans with many uncertain
steps (Sokoban once ``at`` is hidden) most of those checks fall through to SAT. Encoding the plan
again for each ``Λ`` costs far more than solving. Instead the plan is encoded once with a
selector variable ``h_p`` ("``p`` is hidden") per predicate of a *scope*:

- a precondition or goal literal over ``p`` in the scope is ``h_p ∨ l`` (it vanishes when hidden);
- a step may be skipped exactly when some ``h_p`` of its precondition's predicates holds (it is
  then uncertain), and must fire when it applies and none does;
- effects are kept on every atom: an atom of a hidden predicate is never read unguarded, so
  what is written to it cannot matter.

Each check is then one call under the assumptions ``h_p ↔ p ∈ Λ``, and clauses learnt for one
model are sound for every other. The steps kept are the backward cone with every predicate
visible, a superset of each model's cone, so every answer is exact. Steps certain in every model
of the scope keep the constant folding of :mod:`helm_cli.semantics.sat`.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from helm_cli.compiling.compiled import CompiledTask, GroundAction, bits
from helm_cli.semantics.sat import FALSE, TRUE, Encoder

if TYPE_CHECKING:
    from pysat.solvers import Minisat22


def reads(compiled: CompiledTask, actions: Sequence[GroundAction]) -> int:
    """The predicates whose hiding can change the plan's verdict: the goal's and the
    preconditions'."""
    mask = compiled.goal_predicates
    for a in actions:
        mask |= a.pre_predicates
    return mask


class PlanFormula:
    """The plan's formula over the models whose hidden predicates (among those it reads) lie in
    ``scope``; :meth:`valid` answers for one of them."""

    def __init__(
        self, compiled: CompiledTask, actions: Sequence[GroundAction], scope: int, read: int
    ) -> None:
        self.actions = actions  # held: the checker keys formulas on the plan's identity
        self.reads = read  # reads(compiled, actions)
        self.scope = scope & read
        encoder = Encoder(0)
        self.selector = {p: encoder.new() for p in bits(scope)}
        guard: dict[int, int] = {}
        for p, h in self.selector.items():
            for x in bits(compiled.atoms_of(1 << p)):
                guard[x] = h
        guarded = compiled.atoms_of(scope)
        need = compiled.goal_pos | compiled.goal_neg
        kept: list[tuple[GroundAction, int, int]] = []
        for a in reversed(actions):
            if not a.equalities_hold:
                continue  # a no-op in every execution of every model
            add, delete = a.add & need, a.delete & need
            if add | delete:
                kept.append((a, add, delete))
                need |= a.pre_pos | a.pre_neg
        encoder.true = compiled.init & need
        for a, add, delete in reversed(kept):
            selectors = [self.selector[p] for p in bits(a.pre_predicates & scope)]
            if not selectors and not a.schema.nondeterministic:
                encoder.step((True, a.pre_pos, a.pre_neg, add, delete, False))
            else:
                _guarded_step(encoder, guard, guarded, a, add, delete, selectors)
        self.unsatisfiable = False  # a goal literal no model of the scope can reach
        for positive, mask in ((True, compiled.goal_pos), (False, compiled.goal_neg)):
            for x in bits(mask):
                value = encoder.value(x) if positive else -encoder.value(x)
                clause = [lit for lit in (guard.get(x), value) if lit is not None and lit != FALSE]
                if TRUE in clause:
                    continue
                if not clause:
                    self.unsatisfiable = True
                encoder.clauses.append(clause)
        self.size = len(encoder.clauses)
        self._clauses: list[list[int]] | None = encoder.clauses
        self._solver: Minisat22 | None = None

    def valid(self, hidden: int, conflict_budget: int) -> bool | None:
        """Whether some resolution of the uncertain steps reaches the goal in ``M_hidden``
        (``hidden`` may hold predicates the plan does not read, never others outside the
        scope); ``None``: the conflict budget ran out."""
        if self.unsatisfiable:
            return False
        solver = self._solver
        if solver is None:
            from pysat.solvers import Minisat22

            solver = self._solver = Minisat22(bootstrap_with=self._clauses)
            self._clauses = None
        assumptions = [h if hidden >> p & 1 else -h for p, h in self.selector.items()]
        if conflict_budget > 0:
            solver.conf_budget(conflict_budget)
            answer = solver.solve_limited(assumptions=assumptions)
        else:
            answer = solver.solve(assumptions=assumptions)
        return None if answer is None else bool(answer)

    def close(self) -> None:
        if self._solver is not None:
            self._solver.delete()
            self._solver = None


def _guarded_step(
    encoder: Encoder,
    guard: dict[int, int],
    guarded: int,
    action: GroundAction,
    add: int,
    delete: int,
    selectors: list[int],
) -> None:
    """A step that is uncertain in some model of the scope: it may fire only when its
    literals hold or are hidden, and must fire when they hold unless a selector of its
    precondition is on (or its schema is non-deterministic)."""
    variable, true, values = encoder.variable, encoder.true, encoder.values
    constant_true = true & ~variable
    constant_false = ~(variable | true)
    pre_pos, pre_neg = action.pre_pos, action.pre_neg
    if (pre_pos & constant_false | pre_neg & constant_true) & ~guarded:
        return  # a literal no model hides is certainly false: the step never applies
    fired = encoder.new()
    forcing: list[int] | None = None if action.schema.nondeterministic else [fired, *selectors]
    clauses = encoder.clauses
    for mask, sign in ((pre_pos & ~constant_true, 1), (pre_neg & ~constant_false, -1)):
        for x in bits(mask):
            value = sign * values[x] if variable >> x & 1 else FALSE
            h = guard.get(x)
            clause = [-fired] if h is None else [-fired, h]
            if value != FALSE:
                clause.append(value)
                if forcing is not None:
                    forcing.append(-value)
            else:
                forcing = None  # false unless hidden; when hidden, the step may be skipped
            clauses.append(clause)
    if forcing is not None:
        clauses.append(forcing)
    encoder.effects(fired, add, delete)
