"""Exact validity of plans of ADL tasks in an abstract model ``M_Λ`` (SEMANTICS.md §7).

Atoms over ``Λ`` are not tracked: each evaluation of a formula quantifies over its own fresh copy
of the unknown atoms it mentions. Two stages, each exact when it answers:

1. a Kleene three-valued pass over an over-approximation of the reachable states: it may only
   answer where Kleene answers (a goal certainly false: invalid; under ``noop`` a goal certainly
   true: valid; under ``strict`` also only when no step can fail); its "unknown" may hide a
   tautology, so it never lets a step be skipped or an effect be dropped on an unknown;
2. a SAT encoding: per step an "applied" choice guarded by "the precondition is not certainly
   false" (∃u φ) and, under ``noop``, "not applied" by "not certainly true" (∃u ¬φ); one
   "fires" choice per effect whose condition is not constant, guarded the same way; the state
   atoms as full equivalences; solved with `python-sat` under the conflict budget.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

from helm_cli.compiling.compiled import GroundAction
from helm_cli.compiling.formulas import Node, conjoin
from helm_cli.compiling.masks import bits

if TYPE_CHECKING:
    from helm_cli.semantics.abstract import AbstractChecker, ModelCheck

TRUE, FALSE = 1, -1


@dataclass(frozen=True, slots=True)
class AdlStep:
    """A ground action as the user in ``M_Λ`` sees it: formulas keep their hidden atoms (unknown
    to the user), effects keep only their visible atoms."""

    action: GroundAction
    precondition: Node
    effects: tuple[tuple[Node, int, int], ...]  # (condition, visible add, visible delete)
    free: bool  # helm-cli's own FOND "all effects or none": applying is always a choice


def project(actions: Sequence[GroundAction], visible: int) -> list[AdlStep]:
    steps = []
    for a in actions:
        effects = [(conjoin(0, 0, []), a.add & visible, a.delete & visible)]
        effects += [(e.condition, e.add & visible, e.delete & visible) for e in a.effects]
        steps.append(
            AdlStep(
                a,
                a.precondition,
                tuple(e for e in effects if e[1] | e[2]),
                a.schema.nondeterministic,
            )
        )
    return steps


@dataclass
class KleenePass:
    true: int
    false: int
    forced: list[int]  # 1-based steps whose precondition is certainly false where they stand
    may_fail: bool  # some step's precondition may be certainly false (strict: may fail)


def kleene_pass(
    steps: Sequence[AdlStep], true: int, false: int, visible: int, strict: bool
) -> KleenePass:
    forced: list[int] = []
    may_fail = False
    for index, s in enumerate(steps, start=1):
        value = s.precondition.kleene(true, false)
        if value is False:
            forced.append(index)
            if strict:
                return KleenePass(true, false, forced, True)
            continue
        if value is None:
            may_fail = True
        certain = strict or (value is True and not s.free)
        sure_add = sure_del = may_add = may_del = 0
        for condition, add, delete in s.effects:
            fires = condition.kleene(true, false)
            if fires is False:
                continue
            may_add, may_del = may_add | add, may_del | delete
            if fires is True:
                sure_add, sure_del = sure_add | add, sure_del | delete
        new_true = sure_add | (true & ~may_del)
        new_false = ~may_add & (false | sure_del) & visible
        if certain:
            true, false = new_true, new_false
        else:
            true, false = true & new_true, false & new_false
    return KleenePass(true, false, forced, may_fail)


class _Encoder:
    def __init__(self, init: int, hidden: int) -> None:
        self.init = init
        self.hidden = hidden
        self.values: dict[int, int] = {}
        self.clauses: list[list[int]] = [[TRUE]]
        self.top = 1

    def new(self) -> int:
        self.top += 1
        return self.top

    def value(self, atom: int) -> int:
        found = self.values.get(atom)
        if found is not None:
            return found
        return TRUE if self.init >> atom & 1 else FALSE

    # p -> φ, with a fresh copy of the hidden atoms per evaluation --------------------
    def holds(self, node: Node) -> int:
        return self._implied(node, {})

    def _atom(self, atom: int, fresh: dict[int, int]) -> int:
        if self.hidden >> atom & 1:
            if atom not in fresh:
                fresh[atom] = self.new()
            return fresh[atom]
        return self.value(atom)

    def _implied(self, node: Node, fresh: dict[int, int]) -> int:
        lits = [self._atom(x, fresh) for x in bits(node.pos)]
        lits += [-self._atom(x, fresh) for x in bits(node.neg)]
        lits += [self._implied(c, fresh) for c in node.children]
        if node.conjunction:
            if FALSE in lits:
                return FALSE
            lits = [x for x in dict.fromkeys(lits) if x != TRUE]
            if not lits:
                return TRUE
            if len(lits) == 1:
                return lits[0]
            p = self.new()
            self.clauses.extend([-p, x] for x in lits)
            return p
        if TRUE in lits:
            return TRUE
        lits = [x for x in dict.fromkeys(lits) if x != FALSE]
        if not lits:
            return FALSE
        if len(lits) == 1:
            return lits[0]
        p = self.new()
        self.clauses.append([-p, *lits])
        return p

    # full equivalences, for state atoms -------------------------------------------
    def any_of(self, lits: list[int]) -> int:
        if TRUE in lits:
            return TRUE
        lits = [x for x in dict.fromkeys(lits) if x != FALSE]
        if not lits:
            return FALSE
        if len(lits) == 1:
            return lits[0]
        p = self.new()
        self.clauses.extend([p, -x] for x in lits)
        self.clauses.append([-p, *lits])
        return p

    def all_of(self, lits: list[int]) -> int:
        return -self.any_of([-x for x in lits])

    def step(self, s: AdlStep, strict: bool) -> bool:
        """Encode one step; False when every execution certainly fails here (strict)."""
        pre = self.holds(s.precondition)
        if strict:
            if pre == FALSE:
                return False
            if pre != TRUE:
                self.clauses.append([pre])
            applied = TRUE
        elif pre == FALSE:
            return True  # certainly false: a no-op
        else:
            not_pre = TRUE if s.free else self.holds(s.precondition.negated())
            if pre == TRUE and not_pre == FALSE:
                applied = TRUE
            else:
                applied = self.new()
                self.clauses.append([-applied, pre])
                self.clauses.append([applied, not_pre])
        adds: dict[int, list[int]] = {}
        dels: dict[int, list[int]] = {}
        for condition, add, delete in s.effects:
            fires = applied
            if not condition.is_true:
                yes = self.holds(condition)
                if yes == FALSE:
                    continue
                no = self.holds(condition.negated())
                if yes != TRUE or no != FALSE:
                    fires = self.new()
                    self.clauses += [[-fires, applied], [-fires, yes], [-applied, fires, no]]
            for x in bits(add):
                adds.setdefault(x, []).append(fires)
            for x in bits(delete):
                dels.setdefault(x, []).append(fires)
        for x in sorted(set(adds) | set(dels)):
            added = self.any_of(adds.get(x, []))
            deleted = self.any_of(dels.get(x, []))
            self.values[x] = self.any_of([added, self.all_of([self.value(x), -deleted])])
        return True


def solve(
    steps: Sequence[AdlStep],
    init: int,
    hidden: int,
    goal: Node,
    strict: bool,
    conflict_budget: int,
) -> bool | None:
    from pysat.solvers import Solver

    encoder = _Encoder(init, hidden)
    for s in steps:
        if not encoder.step(s, strict):
            return False
    reached = encoder.holds(goal)
    if reached == FALSE:
        return False
    encoder.clauses.append([reached])
    with Solver(name="minisat22", bootstrap_with=encoder.clauses) as solver:
        if conflict_budget > 0:
            solver.conf_budget(conflict_budget)
            answer = solver.solve_limited()
        else:
            answer = solver.solve()
    return None if answer is None else bool(answer)


def check(checker: AbstractChecker, actions: Sequence[GroundAction], lam: int) -> ModelCheck:
    from helm_cli.semantics.abstract import ModelCheck, Verdict
    from helm_cli.semantics.validation import Semantics

    compiled = checker.compiled
    hidden = checker.hidden_atoms(lam)
    universe = (1 << len(compiled.atoms)) - 1
    visible = universe & ~hidden
    strict = checker.semantics is Semantics.STRICT
    steps = project(actions, visible)
    goal = compiled.goal
    init = compiled.init & visible
    quick = kleene_pass(steps, init, visible & ~init, visible, strict)
    if strict and quick.forced:
        index = quick.forced[0]
        why = describe_step(checker, steps[index - 1], index, quick)
        return ModelCheck(Verdict.INVALID, "three-valued", why)
    reached = goal.kleene(quick.true, quick.false)
    if reached is False:
        return ModelCheck(Verdict.INVALID, "three-valued", goal_reason(checker, goal, quick))
    if reached is True and not (strict and quick.may_fail):
        return ModelCheck(Verdict.VALID, "three-valued")
    answer = solve(steps, init, hidden, goal, strict, checker.conflict_budget)
    return checker.sat_answer(answer, "no resolution of the uncertain parts reaches the goal")


def describe_step(checker: AbstractChecker, s: AdlStep, index: int, quick: KleenePass) -> str:
    parts = _false_parts(checker, s.precondition, quick)
    return f"step {index} {s.action.text()} cannot apply, {' '.join(parts)} being false"


def goal_reason(checker: AbstractChecker, goal: Node, quick: KleenePass) -> str:
    return f"goal {' '.join(_false_parts(checker, goal, quick))} cannot be reached"


def _false_parts(checker: AbstractChecker, node: Node, quick: KleenePass) -> list[str]:
    from helm_cli.compiling.formulas import text

    c = checker.compiled
    if not node.conjunction:
        return [text(node, c.atom_text)]
    out = [c.atom_text(i) for i in bits(node.pos & quick.false)]
    out += [f"(not {c.atom_text(i)})" for i in bits(node.neg & quick.true)]
    out += [
        text(k, c.atom_text) for k in node.children if k.kleene(quick.true, quick.false) is False
    ]
    return out


def why_invalid(
    checker: AbstractChecker, actions: Sequence[GroundAction], lam: int, revealed: int
) -> tuple[list[str], list[str]]:
    """Steps certainly blocked by an atom over ``revealed``, and goal parts certainly false."""
    from helm_cli.semantics.validation import Semantics

    compiled = checker.compiled
    hidden = checker.hidden_atoms(lam)
    visible = ((1 << len(compiled.atoms)) - 1) & ~hidden
    strict = checker.semantics is Semantics.STRICT
    steps = project(actions, visible)
    revealed_atoms = compiled.atoms_of(revealed)
    quick = KleenePass(compiled.init & visible, ~compiled.init & visible, [], False)
    blocked: list[str] = []
    # replay the pass step by step so that each blocked step is described in its own state
    for index, s in enumerate(steps, start=1):
        if s.precondition.kleene(quick.true, quick.false) is False and (
            s.precondition.atoms() & revealed_atoms
        ):
            blocked.append(describe_step(checker, s, index, quick))
            if strict:
                return blocked, []
        quick = kleene_pass([s], quick.true, quick.false, visible, strict)
    goal = compiled.goal
    goals = (
        []
        if goal.kleene(quick.true, quick.false) is not False
        else _false_parts(checker, goal, quick)
    )
    return blocked, goals
