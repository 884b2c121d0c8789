"""Exact plan validity in an abstract model ``M_Λ`` (SEMANTICS.md §2).

A model is the bitmask ``Λ`` of dropped predicates. Literals over ``Λ`` vanish from
preconditions, effects, the initial state and the goal; an action whose precondition mentions
``Λ`` is *uncertain*: under ``noop`` it may have applied or not ("all effects or none").

Exactness without blowing up: beliefs (sets of reachable states) grow exponentially with the
number of uncertain steps, so validity is decided in three stages, each exact when it answers:

1. a three-valued pass (certainly true / certainly false / unknown per atom) — an
   over-approximation of the reachable states: a goal literal certainly false proves
   invalidity, every goal literal certainly true proves validity;
2. one witness execution (apply every uncertain step that can apply) — reaching the goal proves
   validity;
3. a SAT encoding with one "fired" variable per uncertain step, linear in the plan's length,
   solved with `python-sat` under a conflict budget; a budget that runs out gives
   ``UNDECIDED``, never a guess.

Under ``strict`` the projection is deterministic and a plain progression is exact.
"""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Sequence
from dataclasses import dataclass
from enum import Enum

from helm_cli.compiling.compiled import CompiledTask, GroundAction
from helm_cli.semantics.validation import Semantics


class Verdict(Enum):
    VALID = "valid"
    INVALID = "invalid"
    UNDECIDED = "undecided"


@dataclass(frozen=True)
class ModelCheck:
    """The answer for one plan in one model, with how it was decided and, if invalid, why."""

    verdict: Verdict
    method: str
    reason: str = ""

    @property
    def valid(self) -> bool:
        return self.verdict is Verdict.VALID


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
    projected: ProjectedStep
    false_pos: int
    true_neg: int


DEFAULT_CONFLICT_BUDGET = 100_000
HIDDEN_CACHE = 4096


class AbstractChecker:
    """Decides plan validity in models of one compiled task; caches projections per ``Λ``."""

    def __init__(
        self,
        compiled: CompiledTask,
        semantics: Semantics,
        conflict_budget: int = DEFAULT_CONFLICT_BUDGET,
    ) -> None:
        self.compiled = compiled
        self.semantics = semantics
        self.conflict_budget = conflict_budget
        # bounded: searches visit millions of models; a projection is a few ANDs to redo
        self._hidden: OrderedDict[int, tuple[int, int]] = OrderedDict()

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
        steps, init, goal_pos, goal_neg = self.view(actions, lam)
        if self.semantics is Semantics.STRICT:
            return self._strict(steps, init, goal_pos, goal_neg)
        return self._noop(steps, init, goal_pos, goal_neg)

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

    # noop: three-valued, witness, SAT -----------------------------------------
    def three_valued(
        self, steps: Sequence[ProjectedStep], init: int
    ) -> tuple[int, int, list[ForcedNoop]]:
        """Certainly-true and certainly-false masks at the end, and the forced no-op steps."""
        universe = (1 << len(self.compiled.atoms)) - 1
        true, false = init, universe & ~init
        forced_noops: list[ForcedNoop] = []
        for index, s in enumerate(steps, start=1):
            if not s.action.equalities_hold or s.pre_pos & false or s.pre_neg & true:
                forced_noops.append(ForcedNoop(index, s, s.pre_pos & false, s.pre_neg & true))
                continue
            certain = s.pre_pos & true == s.pre_pos and s.pre_neg & false == s.pre_neg
            if certain and not s.uncertain:
                true = (true & ~s.delete) | s.add
                false = (false & ~s.add) | (s.delete & ~s.add)
            else:  # join of "applied" and "not applied"
                true &= ~(s.delete & ~s.add)
                false &= ~s.add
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
        steps, init, gp, gn = self.view(actions, lam)
        c = self.compiled
        revealed_atoms = c.atoms_of(revealed)
        if self.semantics is Semantics.STRICT:
            state, failure = self._progress_strict(steps, init)
            if failure:
                return [failure], []
            return [], c.texts(gp & ~state) + [f"(not {t})" for t in c.texts(gn & state)]
        true, false, forced = self.three_valued(steps, init)
        blocked = [
            self.describe_noop(f) for f in forced if (f.false_pos | f.true_neg) & revealed_atoms
        ]
        goals = c.texts(gp & false) + [f"(not {t})" for t in c.texts(gn & true)]
        return blocked, goals

    def describe_noop(self, forced: ForcedNoop) -> str:
        c = self.compiled
        why = c.texts(forced.false_pos) + [f"(not {t})" for t in c.texts(forced.true_neg)]
        why += c.unmet_equalities(forced.projected.action)
        step = f"step {forced.step} {forced.projected.action.text()}"
        return f"{step} cannot apply, {', '.join(why)} being false"

    def _noop(self, steps: list[ProjectedStep], init: int, gp: int, gn: int) -> ModelCheck:
        true, false, forced = self.three_valued(steps, init)
        failure = self._goal_failure(true, false, gp, gn)
        if failure:
            if forced:
                shown = "; ".join(self.describe_noop(f) for f in forced[:3])
                more = f" (+{len(forced) - 3} more)" if len(forced) > 3 else ""
                failure = f"{failure}: {shown}{more}"
            return ModelCheck(Verdict.INVALID, "three-valued", failure)
        if gp & true == gp and gn & false == gn:
            return ModelCheck(Verdict.VALID, "three-valued")
        if self._witness(steps, init, gp, gn):
            return ModelCheck(Verdict.VALID, "witness")
        from helm_cli.semantics.sat import encode_and_solve  # most checks never get here

        answer = encode_and_solve(
            [
                (s.action.equalities_hold, s.pre_pos, s.pre_neg, s.add, s.delete, s.uncertain)
                for s in steps
            ],
            init,
            gp,
            gn,
            self.conflict_budget,
        )
        if answer is None:
            return ModelCheck(
                Verdict.UNDECIDED,
                "sat",
                f"SAT conflict budget ({self.conflict_budget}) exhausted; raise --conflict-budget",
            )
        if answer:
            return ModelCheck(Verdict.VALID, "sat")
        return ModelCheck(
            Verdict.INVALID, "sat", "no resolution of the uncertain steps reaches the goal"
        )

    @staticmethod
    def _witness(steps: Sequence[ProjectedStep], init: int, gp: int, gn: int) -> bool:
        """Apply every step that can apply: the execution users most often have in mind."""
        state = init
        for s in steps:
            if (
                s.action.equalities_hold
                and state & s.pre_pos == s.pre_pos
                and not state & s.pre_neg
            ):
                state = (state & ~s.delete) | s.add
        return state & gp == gp and not state & gn
