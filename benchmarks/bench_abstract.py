"""Validity in abstract models: the exact checker against plain belief tracking, side by side.

Worst case of SEMANTICS.md §2: the long IPC barman and sokoban plans (50 to 150 steps) with a
seeded half of the predicates dropped, checked at the top node; the plan itself and a foil made by
dropping one step. Beliefs are capped at 2^16 states (beyond that they report UNDECIDED, which is
recorded in ``extra_info``); the exact checker never needs a cap here. Also: foil checks per second
in random abstract models of the largest rovers problem (p40, 360 steps).
"""

from __future__ import annotations

import random
from typing import Any

import pytest

from helm_cli.abstraction.predicates import random_predicates
from helm_cli.compiling.compiled import CompiledTask, GroundAction, compile_plan
from helm_cli.loading.load import load_task
from helm_cli.loading.plans import read_plan
from helm_cli.semantics.abstract import AbstractChecker
from helm_cli.semantics.beliefs import belief_check
from helm_cli.semantics.validation import Semantics
from tests.conftest import PLANS, require_benchmarks

CASES = [("barman", "pfile02-005"), ("sokoban", "p02"), ("sokoban", "p07")]


def _load(domain: str, problem: str) -> tuple[CompiledTask, tuple[GroundAction, ...]]:
    root = require_benchmarks()
    task = load_task(root / domain / "domain.pddl", root / domain / f"{problem}.pddl")
    compiled = CompiledTask(task)
    return compiled, compile_plan(compiled, read_plan(PLANS / domain / f"{problem}.plan"))


def _foil(actions: tuple[GroundAction, ...], seed: int) -> tuple[GroundAction, ...]:
    position = random.Random(seed).randrange(len(actions))
    return actions[:position] + actions[position + 1 :]


@pytest.mark.parametrize(("domain", "problem"), CASES)
@pytest.mark.parametrize("which", ["plan", "foil"])
@pytest.mark.parametrize("method", ["exact", "beliefs"])
def test_top_node_half_dropped(
    benchmark: Any, ratios: Any, domain: str, problem: str, which: str, method: str
) -> None:
    compiled, actions = _load(domain, problem)
    plan = actions if which == "plan" else _foil(actions, 1)
    top = compiled.predicate_mask(random_predicates(compiled.task.domain, 0.5, 1))

    def run() -> Any:
        checker = AbstractChecker(compiled, Semantics.NOOP)  # fresh: no projection cache
        if method == "exact":
            return checker.check(plan, top)
        return belief_check(checker, plan, top, max_states=1 << 16)

    benchmark.group = f"abstract validity: {domain} {problem} {which} ({len(plan)} steps)"
    result = benchmark.pedantic(run, rounds=3 if method == "beliefs" else 50, iterations=1)
    benchmark.extra_info.update(verdict=result.verdict.value, decided_by=result.method)
    name = f"{domain}-{problem}-{which}"
    ratios.record(f"{method} {name}", benchmark)
    ratios.compare(f"abstract validity {name}", f"beliefs {name}", f"exact {name}")


def test_foil_checks_per_second_rovers_p40(benchmark: Any) -> None:
    compiled, actions = _load("rovers", "p40")
    rng = random.Random(7)
    names = list(compiled.predicates)
    models = [
        compiled.predicate_mask(rng.sample(names, rng.randint(1, len(names)))) for _ in range(20)
    ]
    foils = [_foil(actions, seed) for seed in range(5)]
    checker = AbstractChecker(compiled, Semantics.NOOP)
    pairs = [(f, m) for f in foils for m in models]

    def run() -> int:
        return sum(checker.check(f, m).valid for f, m in pairs)

    benchmark.group = "foil checks in abstract models of rovers p40 (360 steps)"
    benchmark.extra_info["checks_per_round"] = len(pairs)
    benchmark.pedantic(run, rounds=5, iterations=1, warmup_rounds=1)
    median = benchmark.stats.stats.median if getattr(benchmark, "stats", None) else 0
    if median:
        benchmark.extra_info["checks_per_second"] = round(len(pairs) / median)
