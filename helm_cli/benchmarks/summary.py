"""Averages per table row (domain, |F|), recomputed from the run records alone (pure)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from statistics import fmean

from helm_cli.benchmarks.records import RunRecord, RunStatus

OPTIMAL_METHODS = ("ihs", "blind")  # whose proven costs give the optimum a row is compared with


@dataclass(frozen=True)
class MethodSummary:
    method: str
    runs: int  # runs with an explanation (timeouts included, at their incumbent's cost)
    cost: float | None
    size: float | None
    seconds: float | None  # 𝕄_min + search, what the paper timed
    loading: float | None
    optimal: int  # runs proven optimal
    timeouts: int
    undecided: int


@dataclass(frozen=True)
class Row:
    domain: str
    foil_count: int
    problems: int  # problems with foils for this |F|
    skipped: int  # problems without a robot plan or without enough foils, or that failed
    errors: int  # of those, problems whose worker raised or died
    predicates: float | None  # average |ℙ|
    predicates_cost: float | None  # average C_ℙ
    methods: tuple[MethodSummary, ...]
    optimum: float | None  # average proven optimal cost over the runs where one is known
    greedy_gap: float | None  # average greedy cost / average optimum on the same runs, minus 1

    def method(self, name: str) -> MethodSummary | None:
        return next((m for m in self.methods if m.method == name), None)


def _mean(values: Sequence[float]) -> float | None:
    return fmean(values) if values else None


def _method(records: Sequence[RunRecord], method: str) -> MethodSummary:
    mine = [r for r in records if r.method == method]
    done = [r for r in mine if r.status.has_result and r.cost is not None]
    return MethodSummary(
        method=method,
        runs=len(done),
        cost=_mean([r.cost for r in done if r.cost is not None]),
        size=_mean([float(r.size) for r in done if r.size is not None]),
        seconds=_mean([r.seconds.timed for r in done]),
        loading=_mean([r.seconds.loading for r in done]),
        optimal=sum(r.status is RunStatus.OPTIMAL for r in mine),
        timeouts=sum(r.status is RunStatus.TIMEOUT for r in mine),
        undecided=sum(r.status is RunStatus.UNDECIDED for r in mine),
    )


def optimum_of(records: Sequence[RunRecord]) -> dict[tuple[str, str, int], float]:
    """(domain, problem, |F|) → the proven optimal cost, from the first optimal method with it."""
    best: dict[tuple[str, str, int], float] = {}
    for method in OPTIMAL_METHODS:
        for r in records:
            key = (r.domain, r.problem, r.foil_count)
            if r.method == method and r.status is RunStatus.OPTIMAL and r.cost is not None:
                best.setdefault(key, r.cost)
    return best


def summarise(
    records: Sequence[RunRecord],
    domains: Sequence[str],
    sizes: Sequence[int],
    methods: Sequence[str],
) -> tuple[Row, ...]:
    optimum = optimum_of(records)
    rows = []
    for domain in domains:
        for size in sizes:
            mine = [r for r in records if r.domain == domain and r.foil_count == size]
            if not mine:
                continue
            problems = {r.problem: r for r in mine}
            with_foils = [
                r
                for r in problems.values()
                if r.status not in {RunStatus.NO_FOILS, RunStatus.NO_PLAN}
            ]
            greedy = [
                (r.cost, optimum[(domain, r.problem, size)])
                for r in mine
                if r.method == "greedy"
                and r.cost is not None
                and r.status.has_result
                and (domain, r.problem, size) in optimum
            ]
            known = [optimum[k] for k in optimum if k[0] == domain and k[2] == size]
            gap = None
            if greedy and sum(o for _, o in greedy) > 0:
                gap = sum(c for c, _ in greedy) / sum(o for _, o in greedy) - 1
            rows.append(
                Row(
                    domain=domain,
                    foil_count=size,
                    problems=len(with_foils),
                    skipped=len(problems) - len(with_foils),
                    errors=sum(r.status is RunStatus.ERROR for r in problems.values()),
                    predicates=_mean([float(len(r.predicates)) for r in with_foils]),
                    predicates_cost=_mean([r.predicates_cost for r in with_foils]),
                    methods=tuple(_method(mine, m) for m in methods),
                    optimum=_mean(known),
                    greedy_gap=gap,
                )
            )
    return tuple(rows)
