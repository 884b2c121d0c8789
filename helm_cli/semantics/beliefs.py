"""Plain belief tracking: the de-duplicated set of reachable abstract states, step by step.

Exact but exponential in the number of uncertain steps (SEMANTICS.md §2 reports 27 s on one
barman plan). It stays here as the independent reference the tests and benchmarks compare the
fast checker in :mod:`.abstract` against, with a size limit that turns blow-up into UNDECIDED.
"""

from __future__ import annotations

from collections.abc import Sequence
from itertools import product

from helm_cli.compiling.compiled import GroundAction
from helm_cli.compiling.formulas import Node
from helm_cli.compiling.masks import bits
from helm_cli.semantics.abstract import AbstractChecker, ModelCheck, Verdict
from helm_cli.semantics.validation import Semantics


def belief_check(
    checker: AbstractChecker,
    actions: Sequence[GroundAction],
    lam: int,
    max_states: int = 1 << 16,
    max_unknown: int = 16,
) -> ModelCheck:
    if checker.compiled.adl:
        return adl_belief_check(checker, actions, lam, max_states, max_unknown)
    steps, init, goal_pos, goal_neg = checker.view(actions, lam)
    belief = {init}
    strict = checker.semantics is Semantics.STRICT
    for index, s in enumerate(steps, start=1):
        action = s.action
        successors: set[int] = set()
        for state in belief:
            holds = (
                action.equalities_hold and state & s.pre_pos == s.pre_pos and not state & s.pre_neg
            )
            if not holds:
                if strict:
                    continue  # this execution fails here
                successors.add(state)
                continue
            successors.add((state & ~s.delete) | s.add)
            if s.uncertain and not strict:
                successors.add(state)
        if not successors:
            return ModelCheck(Verdict.INVALID, "beliefs", f"every execution fails at step {index}")
        if len(successors) > max_states:
            return ModelCheck(Verdict.UNDECIDED, "beliefs", f"belief exceeded {max_states} states")
        belief = successors
    if any(state & goal_pos == goal_pos and not state & goal_neg for state in belief):
        return ModelCheck(Verdict.VALID, "beliefs")
    return ModelCheck(Verdict.INVALID, "beliefs", "no reachable state satisfies the goal")


class _TooManyUnknowns(Exception):
    pass


def _outcomes(node: Node, state: int, hidden: int, max_unknown: int = 16) -> set[bool]:
    """The values of ``node`` over every assignment of the hidden atoms it mentions."""
    atoms = list(bits(node.atoms() & hidden))
    if len(atoms) > max_unknown:
        raise _TooManyUnknowns(len(atoms))
    values = set()
    for assignment in product((0, 1), repeat=len(atoms)):
        extra = sum(1 << a for a, v in zip(atoms, assignment, strict=True) if v)
        values.add(node.holds(state | extra))
    return values


def adl_belief_check(
    checker: AbstractChecker,
    actions: Sequence[GroundAction],
    lam: int,
    max_states: int = 1 << 16,
    max_unknown: int = 16,
) -> ModelCheck:
    """SEMANTICS.md §7 read literally: states hold the visible atoms only; a formula is
    certainly true/false/unknown by enumerating its hidden atoms; an unknown precondition under
    noop may apply or not, and every effect whose condition is unknown may fire or not,
    independently. The reference the fast checker in :mod:`.adl` is tested against; a formula
    with more than ``max_unknown`` unknown atoms makes it UNDECIDED rather than run for ever."""
    try:
        return _adl_beliefs(checker, actions, lam, max_states, max_unknown)
    except _TooManyUnknowns as exc:
        return ModelCheck(
            Verdict.UNDECIDED, "beliefs", f"a formula mentions {exc.args[0]} unknown atoms"
        )


def _adl_beliefs(
    checker: AbstractChecker,
    actions: Sequence[GroundAction],
    lam: int,
    max_states: int,
    max_unknown: int,
) -> ModelCheck:
    compiled = checker.compiled
    hidden = checker.hidden_atoms(lam)
    visible = ((1 << len(compiled.atoms)) - 1) & ~hidden
    strict = checker.semantics is Semantics.STRICT
    belief = {compiled.init & visible}
    for index, action in enumerate(actions, start=1):
        effects = [(None, action.add, action.delete)] + [
            (e.condition, e.add, e.delete) for e in action.effects
        ]
        successors: set[int] = set()
        for state in belief:
            pre = _outcomes(action.precondition, state, hidden, max_unknown)
            if pre == {False}:
                if not strict:
                    successors.add(state)
                continue
            if not strict and (False in pre or action.schema.nondeterministic):
                successors.add(state)  # "not applied"
            options: list[list[tuple[int, int]]] = []
            for condition, add, delete in effects:
                fires = (
                    {True}
                    if condition is None
                    else _outcomes(condition, state, hidden, max_unknown)
                )
                choice = [(add, delete)] if True in fires else []
                if False in fires:
                    choice.append((0, 0))
                options.append(choice)
            for picked in product(*options):
                add = delete = 0
                for a, d in picked:
                    add, delete = add | a, delete | d
                successors.add(((state & ~delete) | add) & visible)
        if not successors:
            return ModelCheck(Verdict.INVALID, "beliefs", f"every execution fails at step {index}")
        if len(successors) > max_states:
            return ModelCheck(Verdict.UNDECIDED, "beliefs", f"belief exceeded {max_states} states")
        belief = successors
    if any(True in _outcomes(compiled.goal, state, hidden, max_unknown) for state in belief):
        return ModelCheck(Verdict.VALID, "beliefs")
    return ModelCheck(Verdict.INVALID, "beliefs", "no reachable state satisfies the goal")
