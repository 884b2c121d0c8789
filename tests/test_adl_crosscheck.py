"""ADL plan validation against unified-planning's validator, both ways.

The stored Fast Downward plans of the six ADL domains (tests/data/plans/<domain>/, made by
``scripts/make_plans.py --adl``) and deterministic mutants of each (dropped steps, swapped
neighbours, changed arguments) must get the same verdict from helm-cli's strict validation
(``is_valid`` and ``validate``) as from ``sequential_plan_validator``, which evaluates the
quantifiers, disjunctions and conditional effects itself. Both verdicts must occur: a check that
only ever sees valid plans (or only invalid ones) proves little.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from conftest import PLANS, REPO
from test_up_crosscheck import mutants, plan_text, read_steps
from unified_planning.engines import ValidationResultStatus
from unified_planning.io import PDDLReader
from unified_planning.shortcuts import PlanValidator, get_environment

from helm_cli.compiling.compiled import CompiledTask, compile_plan
from helm_cli.errors import HelmError
from helm_cli.loading.load import load_task
from helm_cli.loading.plans import check_plan, parse_plan_text, read_plan
from helm_cli.semantics.validation import Semantics, is_valid, validate

get_environment().credits_stream = None

ADL_DOMAINS = (
    "airport-adl",
    "assembly",
    "miconic-fulladl",
    "openstacks-opt08-adl",
    "schedule",
    "trucks",
)


def adl_root() -> Path:
    explicit = os.environ.get("HELM_BENCHMARKS_ADL")
    if explicit:
        return Path(explicit)
    ipc = Path(os.environ.get("HELM_BENCHMARKS", REPO.parent / "shared" / "benchmarks" / "ipc"))
    if not ipc.is_absolute():  # `make` exports the default relative to the repository root
        ipc = REPO / ipc
    return ipc.parent / "ipc-adl"


CASES = sorted(
    (path.parent.name, path.stem)
    for path in PLANS.glob("*/*.plan")
    if path.parent.name in ADL_DOMAINS
)


def test_adl_plans_are_stored() -> None:
    assert {d for d, _ in CASES} == set(ADL_DOMAINS)


@pytest.mark.slow
@pytest.mark.parametrize(("domain", "problem"), CASES, ids=[f"{d}/{p}" for d, p in CASES])
def test_strict_validation_agrees_with_up(domain: str, problem: str) -> None:
    root = adl_root()
    if not (root / domain / "domain.pddl").is_file():
        pytest.skip(f"ADL benchmarks not found at {root} (set HELM_BENCHMARKS_ADL)")
    domain_file, problem_file = root / domain / "domain.pddl", root / domain / f"{problem}.pddl"
    task = load_task(domain_file, problem_file)
    compiled = CompiledTask(task)
    up_problem = PDDLReader().parse_problem(str(domain_file), str(problem_file))
    stored = PLANS / domain / f"{problem}.plan"
    steps = read_steps(stored.read_text(encoding="utf-8"))
    plan = read_plan(stored)
    result = validate(compiled, compile_plan(compiled, plan), Semantics.STRICT)
    assert result.valid and result.cost == plan.declared_cost  # the plan's "; cost = N" line

    def accepts(candidate: list[tuple[str, tuple[str, ...]]]) -> bool:
        try:
            check_plan(task, parse_plan_text(plan_text(candidate), "mutant"))
        except HelmError:
            return False
        return True

    verdicts: dict[bool, int] = {True: 0, False: 0}
    with PlanValidator(name="sequential_plan_validator") as validator:
        for label, candidate in [("stored", steps), *mutants(task, steps, problem, accepts, 4)]:
            text = plan_text(candidate)
            actions = compile_plan(compiled, parse_plan_text(text, label))
            up_plan = PDDLReader().parse_plan_string(up_problem, text)
            up = validator.validate(up_problem, up_plan).status is ValidationResultStatus.VALID
            ours = is_valid(compiled, actions, Semantics.STRICT)
            detailed = validate(compiled, actions, Semantics.STRICT)
            assert (ours, detailed.valid) == (up, up), f"{label}: UP {up}, helm {ours}"
            if not up and detailed.first_failure is not None:
                assert detailed.first_failure.unmet, f"{label}: a failure names what fails"
            verdicts[up] += 1
            noop = is_valid(compiled, actions, Semantics.NOOP)
            assert noop == validate(compiled, actions, Semantics.NOOP).valid
            assert noop or not up  # valid under strict implies valid under noop
    assert verdicts[True] >= 1 and verdicts[False] >= 1, verdicts


@pytest.mark.slow
@pytest.mark.parametrize("domain", ADL_DOMAINS)
def test_grounding_reaches_every_stored_plan_action(domain: str) -> None:
    """Relaxed reachability over-approximates: every action of a valid plan is grounded."""
    from helm_cli.compiling.grounding import ground_all

    root = adl_root()
    if not (root / domain / "domain.pddl").is_file():
        pytest.skip(f"ADL benchmarks not found at {root} (set HELM_BENCHMARKS_ADL)")
    for problem in sorted(p for d, p in CASES if d == domain):
        task = load_task(root / domain / "domain.pddl", root / domain / f"{problem}.pddl")
        compiled = CompiledTask(task)
        text = (PLANS / domain / f"{problem}.plan").read_text(encoding="utf-8")
        actions = compile_plan(compiled, parse_plan_text(text, problem))
        grounded = {(a.name, a.args) for a in ground_all(compiled).actions}
        assert {(a.name, a.args) for a in actions} <= grounded, problem
