"""ADL validity checks per second: the exact checker against the §7 belief reference.

airport-adl (``exists``/``forall`` preconditions and ``when`` effects over all segments) and
schedule (many ``when`` effects under ``forall``): the stored Fast Downward plan and a foil made by
dropping one step, in seeded random abstract models (a third to a half of the predicates
dropped), under ``noop``. Also the concrete validation of the same plans (``is_valid``, the ADL
loop). Reported as checks per second and as ratios of medians.
"""

from __future__ import annotations

import os
import random
from pathlib import Path
from typing import Any

import pytest

from helm_cli.compiling.compiled import CompiledTask, GroundAction, compile_plan
from helm_cli.loading.load import load_task
from helm_cli.loading.plans import read_plan
from helm_cli.semantics.abstract import AbstractChecker
from helm_cli.semantics.beliefs import belief_check
from helm_cli.semantics.validation import Semantics, is_valid
from tests.conftest import PLANS, REPO

CASES = [("airport-adl", "p03-airport1-p2"), ("schedule", "probschedule-5-0")]
MODELS = 8


def _root() -> Path:
    explicit = os.environ.get("HELM_BENCHMARKS_ADL")
    if explicit:
        return Path(explicit)
    ipc = Path(os.environ.get("HELM_BENCHMARKS", REPO.parent / "shared" / "benchmarks" / "ipc"))
    return (ipc if ipc.is_absolute() else REPO / ipc).parent / "ipc-adl"


def _load(domain: str, problem: str) -> tuple[CompiledTask, tuple[GroundAction, ...]]:
    root = _root()
    if not (root / domain / "domain.pddl").is_file():
        pytest.skip(f"ADL benchmarks not found at {root} (set HELM_BENCHMARKS_ADL)")
    task = load_task(root / domain / "domain.pddl", root / domain / f"{problem}.pddl")
    compiled = CompiledTask(task)
    return compiled, compile_plan(compiled, read_plan(PLANS / domain / f"{problem}.plan"))


def _pairs(
    compiled: CompiledTask, actions: tuple[GroundAction, ...]
) -> list[tuple[tuple[GroundAction, ...], int]]:
    rng = random.Random(11)
    names = list(compiled.predicates)
    position = rng.randrange(len(actions))
    foil = actions[:position] + actions[position + 1 :]
    models = [
        compiled.predicate_mask(rng.sample(names, rng.randint(len(names) // 3, len(names) // 2)))
        for _ in range(MODELS)
    ]
    return [(plan, m) for plan in (actions, foil) for m in models]


@pytest.mark.parametrize(("domain", "problem"), CASES)
@pytest.mark.parametrize("method", ["exact", "beliefs"])
def test_adl_checks_per_second(
    benchmark: Any, ratios: Any, domain: str, problem: str, method: str
) -> None:
    compiled, actions = _load(domain, problem)
    pairs = _pairs(compiled, actions)

    def run() -> int:
        checker = AbstractChecker(compiled, Semantics.NOOP)  # fresh: no projection cache
        if method == "exact":
            return sum(checker.check(p, m).valid for p, m in pairs)
        return sum(belief_check(checker, p, m, 1 << 8, 8).valid for p, m in pairs)

    benchmark.group = f"ADL abstract validity: {domain} {problem} ({len(actions)} steps)"
    benchmark.pedantic(run, rounds=3 if method == "beliefs" else 10, iterations=1)
    name = f"{domain}-{problem}"
    ratios.record(f"{method} {name}", benchmark)
    ratios.compare(f"ADL validity checks {name}", f"beliefs {name}", f"exact {name}")
    median = benchmark.stats.stats.median if getattr(benchmark, "stats", None) else 0
    if median:
        per_second = round(len(pairs) / median)
        benchmark.extra_info["checks_per_second"] = per_second
        ratios.note(f"ADL {method} {name}: {per_second:,} checks/s ({len(pairs)} per round)")


@pytest.mark.parametrize(("domain", "problem"), CASES)
def test_adl_concrete_validation(benchmark: Any, domain: str, problem: str) -> None:
    compiled, actions = _load(domain, problem)
    benchmark.group = f"ADL concrete validation: {domain} {problem} ({len(actions)} steps)"
    assert benchmark(is_valid, compiled, actions, Semantics.STRICT)
