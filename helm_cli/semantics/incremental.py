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
visible, a superset of each model's cone, so every answer is exact. Atoms whose value is still a
constant are folded away (most steps of a long plan touch only constants, or set atoms to
constants), so the formula is linear in the plan's length and usually small.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

from helm_cli.compiling.compiled import CompiledTask, GroundAction, listed_atoms
from helm_cli.compiling.masks import bits

TRUE, FALSE = 1, -1  # variable 1 is asserted
C_ADD_CLAUSE = "minisat22_add_cl"  # python-sat's C function behind Minisat22.add_clause

if TYPE_CHECKING:
    from pysat.solvers import Minisat22

    from helm_cli.semantics.abstract import ModelCheck


class PlanFormula:
    """The plan's formula over the models whose hidden predicates (among those it reads) lie in
    ``scope``; :meth:`valid` answers for one of them.

    Atom values are literals; an atom missing from ``values`` is still a constant, given by the
    ``true`` mask, so the long deterministic stretches of a plan cost integer operations only.
    Variable 1 is asserted: ``TRUE``/``FALSE`` are constants in clauses. Clauses go to the
    solver as they are made (see :func:`clause_adder`).
    """

    def __init__(
        self,
        compiled: CompiledTask,
        actions: Sequence[GroundAction],
        scope: int,
        read: int,
    ) -> None:
        self.actions = actions  # held: the checker keys formulas on the plan's identity
        self.reads = read  # compiled.reads(actions)
        self.scope = scope & read
        self.selector = {p: i + 2 for i, p in enumerate(bits(self.scope))}
        self._top = 1 + len(self.selector)
        from pysat.solvers import Minisat22

        self._solver: Minisat22 | None = Minisat22()
        self._add, self._handle = clause_adder(self._solver)
        self._add(self._handle, [TRUE])
        self._values: dict[int, int] = {}
        need = compiled.goal_pos | compiled.goal_neg
        kept: list[tuple[GroundAction, int, int]] = []
        bound, written = 0, 0  # the variables the steps can take, and the atoms they write
        for a in reversed(actions):
            if not a.equalities_hold:
                continue  # a no-op in every execution of every model
            add, delete = a.add & need, a.delete & need
            if add | delete:
                kept.append((a, add, delete & ~add))
                need |= a.pre_pos | a.pre_neg
                bound += 1 + (add | delete).bit_count()
                written |= add | delete
        # Variables are numbered downwards, an earlier step's above a later one's: MiniSat
        # solves these formulas faster so (a Sokoban search's solves 20-25%; the same answers,
        # and random numberings do no better than upwards). From a bound: a step takes at most
        # one variable for "fires" and one per atom it writes, less the first write of each
        # atom (there is no variable there yet to overwrite).
        self._top += bound - written.bit_count() + 1
        self._true = compiled.init & need
        # the selector guarding the atoms of each predicate (0: not in the scope, unguarded)
        guard = [0] * len(compiled.predicates)
        for p, h in self.selector.items():
            guard[p] = h
        self._true, self._top = self._encode(kept, guard, compiled.atom_predicates)
        assert self._top > 1 + len(self.selector), "the variable bound was exceeded"
        self.unsatisfiable = False  # a goal literal no model of the scope can reach
        values, true, predicate = self._values, self._true, compiled.atom_predicates
        for sign, mask in ((1, compiled.goal_pos), (-1, compiled.goal_neg)):
            for x in bits(mask):
                v = values.get(x)
                if v is not None:
                    value = sign * v
                else:
                    value = TRUE if (true >> x & 1) == (sign > 0) else FALSE
                if value == TRUE:
                    continue
                hx = guard[predicate[x]]
                if value != FALSE:
                    self._add(self._handle, [hx, value] if hx else [value])
                elif hx:
                    self._add(self._handle, [hx])
                else:
                    self.unsatisfiable = True

    def _encode(
        self, kept: list[tuple[GroundAction, int, int]], guard: list[int], predicate: list[int]
    ) -> tuple[int, int]:
        """Each kept step's clauses, in plan order: first the literal "the step fires" (a
        variable, a constant, or an existing literal), then its writes. Returns the mask of
        atoms still constantly true and the lowest variable used. One loop with everything in
        locals: as three methods per step the calls and attribute loads cost 7% of a Sokoban
        build."""
        selectors: dict[int, list[int]] = {}
        values, get, clause, handle = self._values, self._values.get, self._add, self._handle
        true, top = self._true, self._top
        for a, add, delete in reversed(kept):  # kept runs backwards
            pos, neg, adds, deletes = a.atoms or listed_atoms(a)
            chosen = selectors.get(a.pre_predicates)
            if chosen is None:
                chosen = selectors[a.pre_predicates] = [
                    self.selector[p] for p in bits(a.pre_predicates & self.scope)
                ]
            nondeterministic = a.schema.nondeterministic
            if chosen or nondeterministic:
                # uncertain in some model of the scope, or non-deterministic: a variable. It
                # may fire only when each literal holds or is hidden (h ∨ l), and must fire
                # when every literal holds unless a selector of its precondition is on (the
                # step is then uncertain) or its schema is non-deterministic (no forcing)
                top -= 1
                fired = top
                forcing = None if nondeterministic else [fired, *chosen]
                for x in pos:  # the two loops differ in signs only
                    v = get(x)
                    if v is None:
                        if true >> x & 1:
                            continue  # constantly holds
                        h = guard[predicate[x]]
                        if not h:
                            fired = FALSE  # constantly false, and no model hides it
                            break
                        clause(handle, [-fired, h])
                        forcing = None  # false unless hidden, and then the step may be skipped
                    else:
                        h = guard[predicate[x]]
                        clause(handle, [-fired, h, v] if h else [-fired, v])
                        if forcing is not None:
                            forcing.append(-v)
                if fired == FALSE:
                    continue
                for x in neg:
                    v = get(x)
                    if v is None:
                        if not true >> x & 1:
                            continue
                        h = guard[predicate[x]]
                        if not h:
                            fired = FALSE
                            break
                        clause(handle, [-fired, h])
                        forcing = None
                    else:
                        h = guard[predicate[x]]
                        clause(handle, [-fired, h, -v] if h else [-fired, -v])
                        if forcing is not None:
                            forcing.append(v)
                if fired == FALSE:
                    continue
                if forcing is not None:
                    clause(handle, forcing)
            else:
                # certain in every model of the scope (none of its atoms is guarded): folded
                # where it can be, TRUE when its literals constantly hold, the one literal
                # left itself (long deterministic stretches cost no variable)
                needs: list[int] = []  # the literals that must hold
                for x in pos:
                    v = get(x)
                    if v is not None:
                        needs.append(v)
                    elif not true >> x & 1:
                        fired = FALSE
                        break
                else:
                    for x in neg:
                        v = get(x)
                        if v is not None:
                            needs.append(-v)
                        elif true >> x & 1:
                            fired = FALSE
                            break
                    else:
                        if not needs:
                            fired = TRUE
                        elif len(needs) == 1:
                            fired = needs[0]
                        else:
                            top -= 1
                            fired = top
                            for value in needs:
                                clause(handle, [-fired, value])
                            clause(handle, [fired, *(-value for value in needs)])  # must fire
                if fired == FALSE:
                    continue
            # the writes, cut to the atoms read later (``add`` and ``delete``; the add wins)
            if fired == TRUE:  # constants, in bulk
                for x in adds + deletes:
                    if (add | delete) >> x & 1:
                        values.pop(x, None)
                true = (true & ~delete) | add
                continue
            for x in adds:
                if add >> x & 1:
                    old = get(x)
                    if old is not None:
                        top -= 1
                        clause(handle, [-top, fired, old])
                        clause(handle, [-fired, top])
                        clause(handle, [-old, top])
                        values[x] = top
                    elif not true >> x & 1:  # constantly false: true exactly when it fired
                        values[x] = fired
            for x in deletes:
                if delete >> x & 1:
                    old = get(x)
                    if old is not None:
                        top -= 1
                        clause(handle, [-top, old])
                        clause(handle, [-top, -fired])
                        clause(handle, [-old, fired, top])
                        values[x] = top
                    elif true >> x & 1:  # constantly true: false exactly when it fired
                        values[x] = -fired
        return true, top

    def covers(self, hidden: int) -> bool:
        """Whether this formula answers for ``M_hidden`` (its scope covers what it hides)."""
        return not hidden & self.reads & ~self.scope

    def valid(self, hidden: int, conflict_budget: int) -> bool | None:
        """Whether some resolution of the uncertain steps reaches the goal in ``M_hidden``
        (``hidden`` may hold predicates the plan does not read, never others outside the
        scope); ``None``: the conflict budget ran out."""
        if self.unsatisfiable:
            return False
        solver = self._solver
        assert solver is not None, "a closed formula was asked"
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


def clause_adder(solver: Minisat22) -> tuple[Callable[[object, list[int]], object], object]:
    """The fastest way to give the solver a clause: ``add(handle, clause)``. python-sat's
    ``add_clause`` is a Python method around the C function ``pysolvers.minisat22_add_cl``; on
    formulas of thousands of clauses that wrapper, and a list holding the formula until it was
    loaded, were a third of the loading time (a 5,144-clause Sokoban foil: 1.7 ms through them,
    1.2 ms direct). Should a python-sat release move either name, the public method is used."""
    import pysolvers  # type: ignore[import-not-found]  # python-sat's compiled module

    add = getattr(pysolvers, C_ADD_CLAUSE, None)
    handle = getattr(solver, "minisat", None)
    if add is None or handle is None:
        return (lambda _, clause: solver.add_clause(clause)), None
    return add, handle


class PlanMemo:
    """What a checker keeps about one immutable plan: whether any of its steps is
    non-deterministic, its verdict in the robot's model, the widest model it was asked about
    (so the formula is built once for every model the caller will ask about), and that
    formula."""

    __slots__ = ("_deterministic", "actions", "formula", "robot", "widest")

    def __init__(self, actions: tuple[GroundAction, ...]) -> None:
        self.actions = actions
        self.widest = 0
        self.formula: PlanFormula | None = None
        self.robot: ModelCheck | None = None  # the verdict in the robot's model, once made
        self._deterministic: bool | None = None

    @property
    def deterministic(self) -> bool:
        """No step is non-deterministic: asked only for the robot's model of a FOND domain
        (helm-cli's own abstractions), so most plans never pay the pass."""
        if self._deterministic is None:
            self._deterministic = not any(a.schema.nondeterministic for a in self.actions)
        return self._deterministic

    def formula_for(self, compiled: CompiledTask, lam: int) -> PlanFormula:
        """The plan's incremental formula, rebuilt only if ``Λ`` hides more than it covers."""
        formula = self.formula
        if formula is None or not formula.covers(lam):
            read = compiled.reads(self.actions) if formula is None else formula.reads
            self.close()
            formula = PlanFormula(compiled, self.actions, self.widest, read)
            self.formula = formula
        return formula

    def close(self) -> None:
        if self.formula is not None:
            self.formula.close()
            self.formula = None
