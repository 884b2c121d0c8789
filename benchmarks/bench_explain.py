"""Explanation search on the largest rovers and satellite problems, ℙ = every predicate, 16 foils.

The foils are the stored Fast Downward plan with one step dropped, at 16 seeded positions. ``ihs``
is timed with its number of foil checks, side by side with ``blind`` where ``blind`` finishes
within its timeout; a ``blind`` run that times out is reported in ``extra_info`` and left out of
the ratio (its time is only a lower bound).
"""

from __future__ import annotations

import random
from pathlib import Path
from typing import Any

import pytest

from helm_cli.explain.request import ExplainReport, ExplainRequest, run_explain
from tests.conftest import PLANS, require_benchmarks

CASES = [("rovers", "p40"), ("satellite", "p36-HC-pfile16")]
BLIND_TIMEOUT = 60.0


def _foils(domain: str, problem: str, folder: Path, count: int = 16) -> tuple[str, ...]:
    steps = [
        line
        for line in (PLANS / domain / f"{problem}.plan").read_text().splitlines()
        if line.startswith("(")
    ]
    positions = sorted(random.Random(0).sample(range(len(steps)), count))
    paths = []
    for i, k in enumerate(positions):
        path = folder / f"{domain}-foil-{i:02d}.plan"
        path.write_text("\n".join(steps[:k] + steps[k + 1 :]) + "\n")
        paths.append(str(path))
    return tuple(paths)


@pytest.mark.parametrize(("domain", "problem"), CASES)
@pytest.mark.parametrize("method", ["ihs", "blind"])
def test_explain_all_predicates_16_foils(
    benchmark: Any, ratios: Any, tmp_path: Path, domain: str, problem: str, method: str
) -> None:
    root = require_benchmarks()
    request = ExplainRequest(
        domain=str(root / domain / "domain.pddl"),
        problem=str(root / domain / f"{problem}.pddl"),
        foils=_foils(domain, problem, tmp_path),
        method=method,
        timeout=BLIND_TIMEOUT if method == "blind" else None,
    )

    def run() -> ExplainReport:
        return run_explain(request)

    benchmark.group = f"explain {domain} {problem}: ℙ = all predicates, 16 foils"
    report = benchmark.pedantic(run, rounds=1 if method == "blind" else 3, iterations=1)
    search = report.search
    assert search is not None and report.explanations
    best = report.explanations[0].explanation
    benchmark.extra_info.update(
        status=search.status.value,
        checks=search.checks,
        cost=best.cost,
        size=best.size,
        foils_considered=len(report.abstraction.considered),
    )
    name = f"{domain}-{problem}"
    outcome = "optimal" if search.optimal else f"did not finish within {BLIND_TIMEOUT:g} s"
    ratios.note(
        f"{method} {name}: {outcome}, {search.checks} foil checks, best cost {best.cost:g} "
        f"(size {best.size}), {len(report.abstraction.considered)} foils considered"
    )
    if search.optimal:
        ratios.record(f"{method} {name}", benchmark)
    else:
        benchmark.extra_info["note"] = f"did not finish within {BLIND_TIMEOUT:g} s"
    ratios.compare(f"explain {name}", f"blind {name}", f"ihs {name}")
