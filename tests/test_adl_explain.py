"""Explanations on ADL tasks, checked by a brute force that shares nothing with the search.

On miconic-fulladl (``imply``, ``or``, ``exists``/``forall`` preconditions, conditional effects,
a quantified goal) with foils made from the stored Fast Downward plans, every method under both
semantics must give explanations that refute every considered foil in ``M_{Λ \\ E}`` for every
``Λ`` of 𝕄_min, where validity is decided by the lifted §7 reference of test_adl_semantics and
𝕄_min itself is recomputed from that reference over every node; the optimal methods must reach
the cheapest such set, found by enumerating every subset of ℙ.
"""

from __future__ import annotations

import itertools
from pathlib import Path

import pytest
from conftest import PLANS
from test_adl_crosscheck import adl_root
from test_adl_semantics import reference_valid
from test_up_crosscheck import read_steps

from helm_cli.abstraction.setup import LatticeChoice
from helm_cli.costs import updates_costs
from helm_cli.explain.request import ExplainRequest, run_explain
from helm_cli.loading.load import load_task
from helm_cli.search.registry import METHODS
from helm_cli.semantics.validation import Semantics

DOMAIN = "miconic-fulladl"
PROBLEMS = ("f1-1", "f1-2")
ABSTRACT = ("origin", "destin", "boarded", "served", "lift-at")
OPTIMAL = ("ihs", "astar", "blind")
Step = tuple[str, tuple[str, ...]]


def foils_of(steps: list[Step]) -> list[list[Step]]:
    """Foils a user might propose: the plan without a step, and with two steps swapped."""
    out = [steps[:k] + steps[k + 1 :] for k in range(len(steps))]
    out += [
        [*steps[:k], steps[k + 1], steps[k], *steps[k + 2 :]]
        for k in range(len(steps) - 1)
        if steps[k] != steps[k + 1]
    ]
    return out


def subsets(items: tuple[str, ...]) -> list[frozenset[str]]:
    return [frozenset(c) for n in range(len(items) + 1) for c in itertools.combinations(items, n)]


@pytest.mark.slow
@pytest.mark.parametrize("problem", PROBLEMS)
@pytest.mark.parametrize("semantics", [s.value for s in Semantics])
def test_every_explanation_refutes_every_foil(problem: str, semantics: str, tmp_path: Path) -> None:
    root = adl_root()
    if not (root / DOMAIN / "domain.pddl").is_file():
        pytest.skip(f"ADL benchmarks not found at {root} (set HELM_BENCHMARKS_ADL)")
    domain_file, problem_file = root / DOMAIN / "domain.pddl", root / DOMAIN / f"{problem}.pddl"
    task = load_task(domain_file, problem_file)
    plan_file = PLANS / DOMAIN / f"{problem}.plan"
    strict = semantics == "strict"
    nodes = subsets(ABSTRACT)
    foil_steps: dict[str, list[Step]] = {}
    for i, steps in enumerate(foils_of(read_steps(plan_file.read_text(encoding="utf-8")))):
        if reference_valid(task, steps, frozenset(), strict):
            continue  # valid in the robot's model: no explanation can refute it
        path = tmp_path / f"foil{i}.plan"
        path.write_text("".join("(" + " ".join((n, *a)) + ")\n" for n, a in steps))
        foil_steps[str(path)] = steps
    assert foil_steps
    valid = {
        (name, node): reference_valid(task, steps, node, strict)
        for name, steps in foil_steps.items()
        for node in nodes
    }
    considered = [n for n in foil_steps if any(valid[(n, node)] for node in nodes)]
    consistent = [node for node in nodes if all(valid[(n, node)] for n in considered)]
    minimal = {node for node in consistent if not any(node < other for other in consistent)}
    costs = updates_costs(task, ABSTRACT)

    def explains(e: frozenset[str]) -> bool:
        return all(not valid[(n, lam - e)] for n in considered for lam in minimal)

    cheapest = min((sum(costs[p] for p in e) for e in nodes if explains(e)), default=None)
    for method in METHODS:
        report = run_explain(
            ExplainRequest(
                domain=str(domain_file),
                problem=str(problem_file),
                foils=tuple(foil_steps),
                plan=str(plan_file),
                lattice=LatticeChoice(abstract=",".join(ABSTRACT)),
                method=method,
                semantics=semantics,
            )
        )
        assert set(report.abstraction.considered) == set(considered), method
        got_minimal = {frozenset(names) for _, names in report.models}
        assert got_minimal == minimal, method
        if not considered or not minimal:
            assert not report.explanations
            continue
        assert report.explanations, method
        for explained in report.explanations:
            e = frozenset(explained.explanation.predicates)
            assert explains(e), (method, sorted(e))
            assert explained.failures, method
        if method in OPTIMAL:
            assert report.explanations[0].explanation.cost == cheapest, method


# the shipped plans' foils: the checker equals the reference in every node ---------------------

NODE_CASES = {
    ("miconic-fulladl", "f1-2"): ABSTRACT,
    ("schedule", "probschedule-2-0"): ("busy", "scheduled", "surface-condition", "temperature"),
    ("airport-adl", "p01-airport1-p1"): ("blocked", "is-moving", "facing", "is-pushing"),
}


@pytest.mark.slow
@pytest.mark.parametrize(("domain", "problem"), sorted(NODE_CASES), ids=str)
@pytest.mark.parametrize("semantics", list(Semantics), ids=lambda s: s.value)
def test_checker_equals_reference_on_shipped_foils(
    domain: str, problem: str, semantics: Semantics
) -> None:
    from test_up_crosscheck import plan_text

    from helm_cli.compiling.compiled import CompiledTask, compile_plan
    from helm_cli.loading.plans import parse_plan_text
    from helm_cli.semantics.abstract import AbstractChecker

    root = adl_root()
    if not (root / domain / "domain.pddl").is_file():
        pytest.skip(f"ADL benchmarks not found at {root} (set HELM_BENCHMARKS_ADL)")
    task = load_task(root / domain / "domain.pddl", root / domain / f"{problem}.pddl")
    compiled = CompiledTask(task)
    checker = AbstractChecker(compiled, semantics)
    strict = semantics is Semantics.STRICT
    steps = read_steps((PLANS / domain / f"{problem}.plan").read_text(encoding="utf-8"))
    seen: set[bool] = set()
    for foil in [steps, *foils_of(steps)[:6]]:
        actions = compile_plan(compiled, parse_plan_text(plan_text(foil), "foil"))
        for node in subsets(NODE_CASES[(domain, problem)]):
            expected = reference_valid(task, foil, node, strict)
            got = checker.check(actions, compiled.predicate_mask(node))
            assert got.valid == expected, (foil, sorted(node), got)
            seen.add(expected)
    assert seen == {True, False}
