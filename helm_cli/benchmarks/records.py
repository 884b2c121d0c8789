"""One benchmark run as a frozen record: what went in, what came out, and where the time went."""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum
from typing import Any


class RunStatus(Enum):
    OPTIMAL = "optimal"  # the method proved its explanation cheapest
    FEASIBLE = "feasible"  # an explanation, optimality not proven (greedy, astar --heuristic paper)
    TIMEOUT = "timeout"  # --timeout (or the frontier cap) ended the search; cost is the incumbent
    UNDECIDED = "undecided"  # a validity check ran out of its SAT budget
    NO_PLAN = "no-plan"  # the planner found no robot plan: nothing to perturb
    NO_FOILS = "no-foils"  # fewer foils than |F| could be generated for this ℙ
    ERROR = "error"  # the problem's worker raised or died; the message says why

    @property
    def has_result(self) -> bool:
        return self in {RunStatus.OPTIMAL, RunStatus.FEASIBLE, RunStatus.TIMEOUT}


PHASES = ("loading", "foils", "mmin", "search")


@dataclass(frozen=True)
class Phases:
    """Seconds by phase. ``loading`` and ``foils`` are per problem, shared by its runs."""

    loading: float = 0.0  # parse, check and compile the task, the robot plan and the foils
    foils: float = 0.0  # robot plan (planner or cache) and foil generation
    mmin: float = 0.0  # 𝕄_min: which lattice nodes could have proposed the foils
    search: float = 0.0  # the explanation search itself

    @property
    def timed(self) -> float:
        """What the paper timed: 𝕄_min plus search."""
        return self.mmin + self.search


@dataclass(frozen=True)
class RunRecord:
    domain: str
    problem: str
    domain_file: str
    problem_file: str
    plan_file: str
    plan_source: str  # "stored", "cache" or "planner"
    predicate_seed: int
    predicates: tuple[str, ...]  # ℙ
    predicates_cost: float  # C_ℙ: revealing all of ℙ (updates cost model)
    foil_seed: int
    foil_count: int  # |F|
    foils: tuple[str, ...]  # files written in the output folder, relative to it
    method: str
    heuristic: str
    status: RunStatus
    cost: float | None
    size: int | None
    explanation: tuple[str, ...]
    checks: int
    seconds: Phases = field(default_factory=Phases)
    message: str = ""

    def as_json(self) -> dict[str, Any]:
        return {
            "domain": self.domain,
            "problem": self.problem,
            "inputs": {
                "domain": self.domain_file,
                "problem": self.problem_file,
                "plan": self.plan_file,
                "plan_source": self.plan_source,
            },
            "predicate_seed": self.predicate_seed,
            "predicates": list(self.predicates),
            "predicates_cost": self.predicates_cost,
            "foil_seed": self.foil_seed,
            "foil_count": self.foil_count,
            "foils": list(self.foils),
            "method": self.method,
            "heuristic": self.heuristic or None,
            "status": self.status.value,
            "cost": self.cost,
            "size": self.size,
            "explanation": list(self.explanation),
            "checks": self.checks,
            "seconds": {
                "loading": self.seconds.loading,
                "foils": self.seconds.foils,
                "mmin": self.seconds.mmin,
                "search": self.seconds.search,
            },
            "message": self.message,
        }
