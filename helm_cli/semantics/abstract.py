"""Exact plan validity in an abstract model ``M_Λ`` (SEMANTICS.md §2).

A model is the bitmask ``Λ`` of dropped predicates. Literals over ``Λ`` vanish from
preconditions, effects, the initial state and the goal; an action whose precondition mentions
``Λ`` is *uncertain*: under ``noop`` it may have applied or not ("all effects or none").

Exactness without blowing up: beliefs (sets of reachable states) grow exponentially with the
number of uncertain steps, so validity is decided in stages, each exact when it answers, on the
plan's backward cone of influence (:meth:`AbstractChecker.cone`: the steps whose effects reach
an atom the goal, or a later step that matters, reads; the others cannot change the verdict):

1. a three-valued pass (certainly true / certainly false / unknown per atom) — an
   over-approximation of the reachable states: a goal literal certainly false proves
   invalidity, every goal literal certainly true proves validity;
2. two witness executions (every uncertain step that can apply fires; none does) — reaching
   the goal proves validity;
3. exact belief tracking, each state cut to the atoms that still matter, given up past
   ``belief_limit`` states;
4. a SAT encoding with one "fired" variable per uncertain step, linear in the plan's length,
   solved with `python-sat` under a conflict budget; a budget that runs out gives
   ``UNDECIDED``, never a guess. One formula per plan serves every model asked about
   (:mod:`helm_cli.semantics.incremental`), so later checks of that plan go straight to it,
   first with ``QUICK_CONFLICTS`` conflicts, then (if that was not enough) after stages 1-2.

Under ``strict`` the projection is deterministic and a plain progression is exact.
"""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from enum import Enum
from functools import cache, cached_property
from typing import TYPE_CHECKING

from helm_cli.compiling.compiled import CompiledTask, GroundAction
from helm_cli.semantics.validation import Semantics, is_valid

if TYPE_CHECKING:
    from helm_cli.semantics.incremental import PlanMemo


class Verdict(Enum):
    VALID = "valid"
    INVALID = "invalid"
    UNDECIDED = "undecided"


@dataclass(frozen=True)
class ModelCheck:
    """The answer for one plan in one model, with how it was decided and, if invalid, why.

    ``why`` may be a function: wording a failure costs a full pass over the plan, and searches
    read only verdicts, so the words are made the first time :attr:`reason` is read.
    """

    verdict: Verdict
    method: str
    why: str | Callable[[], str] = field(default="", compare=False)

    @cached_property
    def reason(self) -> str:
        return self.why if isinstance(self.why, str) else self.why()

    @property
    def valid(self) -> bool:
        return self.verdict is Verdict.VALID

    def __reduce__(self) -> tuple[type[ModelCheck], tuple[Verdict, str, str]]:
        """Pickled (to a worker process, the task cache) with its words made."""
        return (ModelCheck, (self.verdict, self.method, self.reason))


@dataclass(frozen=True, slots=True)
class ProjectedStep:
    """A ground action as the user in ``M_Λ`` sees it."""

    action: GroundAction
    pre_pos: int
    pre_neg: int
    add: int
    delete: int
    uncertain: bool


@dataclass(frozen=True, slots=True)
class ForcedNoop:
    """A step that certainly cannot apply: the literals certainly violated before it."""

    step: int
    action: GroundAction
    false_pos: int
    true_neg: int


# a step of the cone: (visible pre+, visible pre-, add, delete, uncertain)
ConeStep = tuple[int, int, int, int, bool]

DEFAULT_CONFLICT_BUDGET = 100_000
# reachable states on the cone (atoms that still matter) tracked before falling back to SAT:
# one-hot structure (a robot's position) keeps most beliefs tiny, where three-valued loses it
DEFAULT_BELIEF_LIMIT = 32
HIDDEN_CACHE = 4096
PLAN_FORMULAS = 64  # plans whose SAT formula is kept (a search has one per foil)
QUICK_CONFLICTS = 10  # a solve on a plan's formula, before the witnesses get a turn


class AbstractChecker:
    """Decides plan validity in models of one compiled task; caches projections per ``Λ``."""

    def __init__(
        self,
        compiled: CompiledTask,
        semantics: Semantics,
        conflict_budget: int = DEFAULT_CONFLICT_BUDGET,
        belief_limit: int = DEFAULT_BELIEF_LIMIT,
    ) -> None:
        self.compiled = compiled
        self.semantics = semantics
        self.conflict_budget = conflict_budget
        self.belief_limit = belief_limit  # 0: straight to SAT
        # bounded: searches visit millions of models; a projection is a few ANDs to redo
        self._hidden: OrderedDict[int, tuple[int, int]] = OrderedDict()
        self._plans: OrderedDict[int, PlanMemo] = OrderedDict()

    def hidden_atoms(self, lam: int) -> int:
        version = self.compiled.version
        cached = self._hidden.get(lam)
        if cached is None or cached[0] != version:
            cached = (version, self.compiled.atoms_of(lam))
            self._hidden[lam] = cached
            if len(self._hidden) > HIDDEN_CACHE:
                self._hidden.popitem(last=False)
        else:
            self._hidden.move_to_end(lam)
        return cached[1]

    def view(
        self, actions: Sequence[GroundAction], lam: int
    ) -> tuple[list[ProjectedStep], int, int, int]:
        """The plan's actions, the initial state and the goal (+, -) as the user in ``M_Λ``
        sees them; one projection per check, on the hot path of every search."""
        visible = ~self.hidden_atoms(lam)
        c = self.compiled
        steps = [
            ProjectedStep(
                a,
                a.pre_pos & visible,
                a.pre_neg & visible,
                a.add & visible,
                a.delete & visible,
                bool(a.pre_predicates & lam) or a.schema.nondeterministic,
            )
            for a in actions
        ]
        return steps, c.init & visible, c.goal_pos & visible, c.goal_neg & visible

    def check(self, actions: Sequence[GroundAction], lam: int) -> ModelCheck:
        if self.compiled.adl:  # formulas and conditional effects: SEMANTICS.md §7
            from helm_cli.semantics import adl

            return adl.check(self, actions, lam)
        if self.semantics is Semantics.NOOP:
            return self._noop_sliced(actions, lam)
        steps, init, goal_pos, goal_neg = self.view(actions, lam)
        return self._strict(steps, init, goal_pos, goal_neg)

    def cone(
        self, actions: Sequence[GroundAction], lam: int
    ) -> tuple[list[ConeStep], list[int], int]:
        """The steps that can matter under ``noop``, effects cut to the atoms read later.

        Backward cone of influence: an atom matters after step ``i`` when the goal or a later
        step that matters reads it; a step matters when its (visible) effects write an atom that
        matters after it. Under ``noop`` a step never makes the execution fail, so a step that
        does not matter changes nothing the rest of the plan or the goal can see: dropping it,
        and cutting effects to the atoms that matter, keeps every verdict exact. No
        per-step objects are built: this is the hot path of every search. Returns the steps,
        the atoms that matter after each, and those that matter at the start.
        """
        c = self.compiled
        visible = ~self.hidden_atoms(lam)
        need = (c.goal_pos | c.goal_neg) & visible
        if not need:
            return [], [], 0  # the goal is hidden: no step can matter (a pass over the plan saved)
        kept: list[ConeStep] = []
        after: list[int] = []
        for a in reversed(actions):
            if not a.equalities_hold:
                continue  # certainly never applies: a no-op in every execution
            add, delete = a.add & need, a.delete & need
            if add | delete:
                pre_pos, pre_neg = a.pre_pos & visible, a.pre_neg & visible
                uncertain = bool(a.pre_predicates & lam) or a.schema.nondeterministic
                kept.append((pre_pos, pre_neg, add, delete, uncertain))
                after.append(need)
                need |= pre_pos | pre_neg
        kept.reverse()
        after.reverse()
        return kept, after, need

    def _noop_sliced(self, actions: Sequence[GroundAction], lam: int) -> ModelCheck:
        """§2 under ``noop`` on the cone: three-valued, two witnesses, then SAT."""
        c = self.compiled
        if not isinstance(actions, tuple):
            actions = tuple(actions)  # kept by identity with its formula: must not change
        memo = self._memo(actions, lam)
        if not lam and (not c.fond or memo.deterministic):  # the robot's model: a progression
            if memo.robot is None:  # asked by 𝕄_min and again by the search
                memo.robot = (
                    ModelCheck(Verdict.VALID, "progression")
                    if is_valid(c, actions, Semantics.NOOP)
                    else ModelCheck(
                        Verdict.INVALID, "progression", lambda: self._noop_failure(actions, lam)
                    )
                )
            return memo.robot
        formula = memo.formula
        probed = False
        if formula is not None and formula.covers(lam):
            # the plan already has a formula: a solve under assumptions usually costs less than
            # the cheap stages (the cone alone is a pass over the plan). One that needs more
            # than a few conflicts may be a valid model a witness shows at once (Sokoban: 1.7 ms
            # of solving against 0.1 ms), so the witnesses get a turn before the full budget.
            quick = self.quick_budget()
            answer = formula.valid(lam, quick)
            if answer is not None or quick == self.conflict_budget:
                return self.sat_answer(answer, lambda: self._sat_failure(actions, lam))
            probed = True
        visible = ~self.hidden_atoms(lam)
        steps, after, need = self.cone(actions, lam)
        init, gp, gn = c.init & visible & need, c.goal_pos & visible, c.goal_neg & visible
        true, false = init, need & ~init
        for pre_pos, pre_neg, add, delete, uncertain in steps:
            if pre_pos & false or pre_neg & true:
                continue
            if not uncertain and pre_pos & true == pre_pos and pre_neg & false == pre_neg:
                true = (true & ~delete) | add
                false = (false & ~add) | (delete & ~add)
            else:
                true &= ~(delete & ~add)
                false &= ~add
        if gp & false or gn & true:  # the full pass words the reason (same goal literals)
            return ModelCheck(
                Verdict.INVALID, "three-valued", lambda: self._noop_failure(actions, lam)
            )
        if gp & true == gp and gn & false == gn:
            return ModelCheck(Verdict.VALID, "three-valued")
        if _reaches(steps, init, gp, gn, True) or _reaches(steps, init, gp, gn, False):
            return ModelCheck(Verdict.VALID, "witness")
        # after a probe the formula exists and will answer; beliefs would only delay it
        found = None if probed else _belief(steps, after, init, gp, gn, self.belief_limit)
        if found is not None:
            verdict = Verdict.VALID if found else Verdict.INVALID
            why = "" if found else "no resolution of the uncertain steps reaches the goal"
            return ModelCheck(verdict, "belief", why)
        answer = memo.formula_for(c, lam).valid(lam, self.conflict_budget)
        return self.sat_answer(answer, lambda: self._sat_failure(actions, lam))

    def quick_budget(self) -> int:
        """The conflicts a solve on an existing formula gets before the witnesses are tried."""
        budget = self.conflict_budget
        return QUICK_CONFLICTS if budget <= 0 else min(QUICK_CONFLICTS, budget)

    def _memo(self, actions: tuple[GroundAction, ...], lam: int) -> PlanMemo:
        """What the checker keeps about an immutable plan: the widest model it was asked about
        (so its SAT formula is built once, for every model the caller will ask about), and
        that formula."""
        key = id(actions)
        memo = self._plans.get(key)
        if memo is None or memo.actions is not actions:  # new, or an id reused
            memo = self._plans[key] = _plan_memo()(actions)
            if len(self._plans) > PLAN_FORMULAS:
                self._plans.popitem(last=False)[1].close()
        else:
            self._plans.move_to_end(key)
        memo.widest |= lam
        return memo

    def sat_answer(self, answer: bool | None, why: str | Callable[[], str]) -> ModelCheck:
        """The check a SAT answer makes (``None``: the conflict budget ran out); ``why`` words
        an invalid one."""
        if answer is None:
            return ModelCheck(
                Verdict.UNDECIDED,
                "sat",
                f"SAT conflict budget ({self.conflict_budget}) exhausted; raise --conflict-budget",
            )
        if answer:
            return ModelCheck(Verdict.VALID, "sat")
        return ModelCheck(Verdict.INVALID, "sat", why)

    def _sat_failure(self, actions: Sequence[GroundAction], lam: int) -> str:
        """The three-valued words where they exist (the goal literals certainly missed), else
        what SAT proved."""
        generic = "no resolution of the uncertain steps reaches the goal"
        return self._noop_failure(actions, lam) or generic

    # strict: deterministic -------------------------------------------------------
    def _progress_strict(self, steps: Sequence[ProjectedStep], init: int) -> tuple[int, str]:
        """The state reached, and why the first failing step fails ("" when none does)."""
        c = self.compiled
        state = init
        for index, s in enumerate(steps, start=1):
            if not (
                s.action.equalities_hold
                and state & s.pre_pos == s.pre_pos
                and not state & s.pre_neg
            ):
                unmet = (
                    c.texts(s.pre_pos & ~state)
                    + [f"(not {t})" for t in c.texts(s.pre_neg & state)]
                    + c.unmet_equalities(s.action)
                )
                return (
                    state,
                    f"step {index} {s.action.text()} fails: {', '.join(unmet)} does not hold",
                )
            state = (state & ~s.delete) | s.add
        return state, ""

    def _strict(self, steps: list[ProjectedStep], init: int, gp: int, gn: int) -> ModelCheck:
        state, failure = self._progress_strict(steps, init)
        failure = failure or self._goal_failure(state, ~state, gp, gn)
        if failure:
            return ModelCheck(Verdict.INVALID, "progression", failure)
        return ModelCheck(Verdict.VALID, "progression")

    def _goal_failure(self, true: int, false: int, gp: int, gn: int) -> str:
        """Why the goal is certainly missed ("" when no goal literal is certainly violated)."""
        missing = gp & false
        present = gn & true
        if not (missing or present):
            return ""
        goals = self.compiled.texts(missing) + [f"(not {t})" for t in self.compiled.texts(present)]
        return f"goal {', '.join(goals)} cannot be reached"

    # noop: three-valued wording -------------------------------------------------
    def three_valued(
        self, actions: Sequence[GroundAction], lam: int
    ) -> tuple[int, int, list[ForcedNoop]]:
        """Certainly-true and certainly-false masks at the end (over the whole plan, not the
        cone: the words name every step that cannot apply), and the forced no-op steps."""
        c = self.compiled
        visible = ~self.hidden_atoms(lam)
        universe = (1 << len(c.atoms)) - 1
        true = c.init & visible
        false = universe & ~true
        forced_noops: list[ForcedNoop] = []
        for index, a in enumerate(actions, start=1):
            pre_pos, pre_neg = a.pre_pos & visible, a.pre_neg & visible
            if not a.equalities_hold or pre_pos & false or pre_neg & true:
                forced_noops.append(ForcedNoop(index, a, pre_pos & false, pre_neg & true))
                continue
            add, delete = a.add & visible, a.delete & visible
            certain = pre_pos & true == pre_pos and pre_neg & false == pre_neg
            if certain and not (a.pre_predicates & lam or a.schema.nondeterministic):
                true = (true & ~delete) | add
                false = (false & ~add) | (delete & ~add)
            else:  # join of "applied" and "not applied"
                true &= ~(delete & ~add)
                false &= ~add
        return true, false, forced_noops

    def why_invalid(
        self, actions: Sequence[GroundAction], lam: int, revealed: int
    ) -> tuple[list[str], list[str]]:
        """Blocked steps and unreachable goal literals of a plan in ``M_Λ``.

        Steps are listed when they certainly cannot apply because of a literal over a predicate
        in ``revealed``: the "why it now fails" of an explanation.
        """
        if self.compiled.adl:
            from helm_cli.semantics import adl

            return adl.why_invalid(self, actions, lam, revealed)
        c = self.compiled
        visible = ~self.hidden_atoms(lam)
        gp, gn = c.goal_pos & visible, c.goal_neg & visible
        revealed_atoms = c.atoms_of(revealed)
        if self.semantics is Semantics.STRICT:
            steps, init, _, _ = self.view(actions, lam)
            state, failure = self._progress_strict(steps, init)
            if failure:
                return [failure], []
            return [], c.texts(gp & ~state) + [f"(not {t})" for t in c.texts(gn & state)]
        true, false, forced = self.three_valued(actions, lam)
        blocked = [
            self.describe_noop(f) for f in forced if (f.false_pos | f.true_neg) & revealed_atoms
        ]
        goals = c.texts(gp & false) + [f"(not {t})" for t in c.texts(gn & true)]
        return blocked, goals

    def describe_noop(self, forced: ForcedNoop) -> str:
        c = self.compiled
        why = c.texts(forced.false_pos) + [f"(not {t})" for t in c.texts(forced.true_neg)]
        why += c.unmet_equalities(forced.action)
        step = f"step {forced.step} {forced.action.text()}"
        return f"{step} cannot apply, {', '.join(why)} being false"

    def _noop_failure(self, actions: Sequence[GroundAction], lam: int) -> str:
        """The words for a plan the sliced three-valued pass proved invalid: the goal literals
        certainly missed and the first steps that certainly cannot apply."""
        c = self.compiled
        visible = ~self.hidden_atoms(lam)
        true, false, forced = self.three_valued(actions, lam)
        failure = self._goal_failure(true, false, c.goal_pos & visible, c.goal_neg & visible)
        if failure and forced:
            shown = "; ".join(self.describe_noop(f) for f in forced[:3])
            more = f" (+{len(forced) - 3} more)" if len(forced) > 3 else ""
            failure = f"{failure}: {shown}{more}"
        return failure


@cache
def _plan_memo() -> type[PlanMemo]:
    """The class, imported on first use: commands that never check a plan in a model (such as
    ``validate``) do not load the SAT side."""
    from helm_cli.semantics.incremental import PlanMemo

    return PlanMemo


def _reaches(steps: Sequence[ConeStep], init: int, gp: int, gn: int, fire: bool) -> bool:
    """One deterministic resolution: every uncertain step that can apply fires (``fire``), or
    none does; reaching the goal proves validity."""
    state = init
    for pre_pos, pre_neg, add, delete, uncertain in steps:
        if (fire or not uncertain) and state & pre_pos == pre_pos and not state & pre_neg:
            state = (state & ~delete) | add
    return state & gp == gp and not state & gn


def _belief(
    steps: Sequence[ConeStep],
    after: Sequence[int],
    init: int,
    gp: int,
    gn: int,
    limit: int,
) -> bool | None:
    """Exact reachable states on the cone, each cut to the atoms that matter after the step (so
    executions differing only in what nothing reads again merge); ``None`` once more than
    ``limit`` states are reachable."""
    if limit <= 0:
        return None
    belief = {init}
    for (pre_pos, pre_neg, add, delete, uncertain), keep in zip(steps, after, strict=True):
        reached: set[int] = set()
        for state in belief:
            if state & pre_pos == pre_pos and not state & pre_neg:
                reached.add(((state & ~delete) | add) & keep)
                if uncertain:
                    reached.add(state & keep)
            else:
                reached.add(state & keep)
        if len(reached) > limit:
            return None
        belief = reached
    return any(state & gp == gp and not state & gn for state in belief)
