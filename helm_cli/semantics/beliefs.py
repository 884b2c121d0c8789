"""Plain belief tracking: the de-duplicated set of reachable abstract states, step by step.

Exact but exponential in the number of uncertain steps (SEMANTICS.md §2 reports 27 s on one
barman plan). It stays here as the independent reference the tests and benchmarks compare the
fast checker in :mod:`.abstract` against, with a size limit that turns blow-up into UNDECIDED.
"""

from __future__ import annotations

from collections.abc import Sequence

from helm_cli.compiling.compiled import GroundAction
from helm_cli.semantics.abstract import AbstractChecker, ModelCheck, Verdict
from helm_cli.semantics.validation import Semantics


def belief_check(
    checker: AbstractChecker, actions: Sequence[GroundAction], lam: int, max_states: int = 1 << 16
) -> ModelCheck:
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
