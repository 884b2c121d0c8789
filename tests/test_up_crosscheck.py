"""Cross-check plan validity against unified-planning's validator and an independent reference.

For every stored Fast Downward plan of the first IPC problems (tests/data/plans, minus the two
360-step plans, which take too long under UP's validator) and a set of deterministic mutants of
each (dropped steps, swapped neighbours, one argument replaced by another object of a compatible
type), this module checks that

* helm-cli's strict ``is_valid`` and ``validate(...).valid`` agree with unified-planning's
  ``sequential_plan_validator`` (PDDL semantics: an inapplicable step makes the plan invalid);
* helm-cli's noop semantics (``is_valid``, ``validate``, its no-op steps and unmet goals) agree
  with a small frozenset reference written here, which applies the lifted action schemas of the
  :class:`Task` by substitution and does not use :class:`CompiledTask`;
* the cost of each stored plan equals its ``; cost = N`` line and UP's metric value.

UP problems are parsed once per module (parsing is the slow part), and each plan's comparisons are
computed once and shared by the tests that look at them.
"""

from __future__ import annotations

import random
import re
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest
from conftest import PLANS, ipc_problem_path, require_benchmarks
from unified_planning.engines import ValidationResultStatus
from unified_planning.io import PDDLReader
from unified_planning.shortcuts import PlanValidator, get_environment

from helm_cli.compiling.compiled import CompiledTask, compile_plan
from helm_cli.errors import HelmError
from helm_cli.loading.load import load_task
from helm_cli.loading.plans import check_plan, parse_plan_text
from helm_cli.loading.task import AtomSchema, GroundAtom, Task, literal_text
from helm_cli.semantics.validation import Semantics, is_valid, validate

get_environment().credits_stream = None

IPC_DOMAINS = ("barman", "rovers", "satellite", "sokoban", "woodworking")  # ADL: test_adl_*.py
SKIP = {("rovers", "p40"), ("satellite", "p36-HC-pfile16")}  # 360 steps each: too slow for UP
CASES = sorted(
    (path.parent.name, path.stem)
    for path in PLANS.glob("*/*.plan")
    if (path.parent.name, path.stem) not in SKIP and path.parent.name in IPC_DOMAINS
)
MIN_COMPARED = 200

Step = tuple[str, tuple[str, ...]]
_STEP = re.compile(r"^\s*\(([^()]*)\)\s*$")


def read_steps(text: str) -> list[Step]:
    """The steps of a plan file, parsed here (not by helm-cli) so mutants start independently."""
    steps = []
    for line in text.splitlines():
        code = line.partition(";")[0]
        if not code.strip():
            continue
        match = _STEP.match(code)
        assert match is not None, line
        name, *args = match.group(1).lower().split()
        steps.append((name, tuple(args)))
    return steps


def plan_text(steps: Sequence[Step]) -> str:
    return "".join("(" + " ".join((name, *args)) + ")\n" for name, args in steps)


# mutants -------------------------------------------------------------------------------------


def _positions(n: int, count: int) -> list[int]:
    """``count`` spread-out positions in ``range(n)``: first, last and evenly in between."""
    if n <= 0:
        return []
    return sorted({round(i * (n - 1) / max(count - 1, 1)) for i in range(count)})


def mutants(
    task: Task,
    steps: list[Step],
    seed: str,
    accepts: Callable[[list[Step]], bool],
    per_kind: int = 5,
) -> list[tuple[str, list[Step]]]:
    """Deterministic mutants: drops, neighbour swaps, and type-correct argument changes.

    Argument changes are drawn with ``random.Random(seed)`` among the objects of the parameter's
    type, and kept only when ``accepts`` (helm-cli's plan checker) does: a changed argument can
    name a cost ``(f ...)`` the problem gives no value, which the checker rightly rejects.
    """
    out: list[tuple[str, list[Step]]] = []
    n = len(steps)
    for k in _positions(n, per_kind):
        out.append((f"drop {k + 1}", steps[:k] + steps[k + 1 :]))
    for k in _positions(n - 1, per_kind):
        if steps[k] != steps[k + 1]:
            swapped = [*steps[:k], steps[k + 1], steps[k], *steps[k + 2 :]]
            out.append((f"swap {k + 1}/{k + 2}", swapped))
    rng = random.Random(seed)
    changed = 0
    for _ in range(50 * per_kind):
        if changed == per_kind:
            break
        k = rng.randrange(n)
        name, args = steps[k]
        schema = task.domain.actions[name]
        if not args:
            continue
        i = rng.randrange(len(args))
        others = [o for o in task.objects_of_type(schema.params[i].types) if o != args[i]]
        if not others:
            continue
        new_args = (*args[:i], rng.choice(sorted(others)), *args[i + 1 :])
        label = f"step {k + 1} arg {i + 1} {args[i]}->{new_args[i]}"
        mutant = [*steps[:k], (name, new_args), *steps[k + 1 :]]
        if accepts(mutant):
            out.append((label, mutant))
            changed += 1
    unique: dict[str, tuple[str, list[Step]]] = {}
    for label, mutant in out:
        unique.setdefault(plan_text(mutant), (label, mutant))
    return [m for m in unique.values() if m[1] != steps]


# independent reference -----------------------------------------------------------------------


@dataclass(frozen=True)
class Reference:
    valid: bool
    noop_steps: tuple[int, ...]  # 1-based; under strict semantics at most the failing step
    unmet_goals: frozenset[str]
    final: frozenset[GroundAtom]


def reference_run(task: Task, steps: Sequence[Step], strict: bool) -> Reference:
    """Progress frozenset states through the lifted schemas of ``task`` (no CompiledTask)."""
    state = frozenset(task.problem.init)
    noops: list[int] = []
    for index, (name, args) in enumerate(steps, start=1):
        schema = task.domain.actions[name]
        binding = {p.name: a for p, a in zip(schema.params, args, strict=True)}

        def ground(atom: AtomSchema, binding: dict[str, str] = binding) -> GroundAtom:
            return (atom.predicate, *(binding.get(t, t) for t in atom.args))

        holds = all((ground(lit.atom) in state) == lit.positive for lit in schema.pre) and all(
            (binding.get(e.left, e.left) == binding.get(e.right, e.right)) == e.positive
            for e in schema.equalities
        )
        if holds:
            deleted = {ground(a) for a in schema.delete}
            added = {ground(a) for a in schema.add}
            state = (state - deleted) | added
            continue
        noops.append(index)
        if strict:
            return Reference(False, tuple(noops), frozenset(), state)
    unmet = frozenset(
        literal_text(atom, positive)
        for atom, positive in task.problem.goal
        if (atom in state) != positive
    )
    return Reference(not unmet, tuple(noops), unmet, state)


# the comparisons -----------------------------------------------------------------------------


@dataclass(frozen=True)
class Comparison:
    label: str
    steps: int
    up: bool
    strict_is_valid: bool
    strict_validate: bool
    strict_first_failure: int | None
    strict_reference: Reference
    noop_is_valid: bool
    noop_validate: bool
    noop_steps: tuple[int, ...]
    noop_unmet_goals: frozenset[str]
    noop_reference: Reference
    cost: float
    up_cost: float | None

    def up_mismatch(self) -> str | None:
        ours = (self.strict_is_valid, self.strict_validate)
        if ours == (self.up, self.up):
            return None
        return f"{self.label}: UP valid={self.up}, is_valid={ours[0]}, validate={ours[1]}"

    def reference_mismatches(self) -> Iterator[str]:
        strict, noop = self.strict_reference, self.noop_reference
        if strict.valid != self.strict_is_valid or strict.valid != self.up:
            yield f"{self.label}: strict reference valid={strict.valid}, UP={self.up}"
        failing = strict.noop_steps[0] if strict.noop_steps else None
        if failing != self.strict_first_failure:
            yield f"{self.label}: strict first failure {self.strict_first_failure}, ref {failing}"
        if (self.noop_is_valid, self.noop_validate) != (noop.valid, noop.valid):
            yield (
                f"{self.label}: noop reference valid={noop.valid}, is_valid={self.noop_is_valid},"
                f" validate={self.noop_validate}"
            )
        if self.noop_steps != noop.noop_steps:
            yield f"{self.label}: noop steps {self.noop_steps}, reference {noop.noop_steps}"
        if self.noop_unmet_goals != noop.unmet_goals:
            yield (
                f"{self.label}: noop unmet goals {sorted(self.noop_unmet_goals)}, reference"
                f" {sorted(noop.unmet_goals)}"
            )


@dataclass(frozen=True)
class CaseResult:
    stored: Comparison
    declared_cost: float | None
    mutants: tuple[Comparison, ...]

    @property
    def all(self) -> tuple[Comparison, ...]:
        return (self.stored, *self.mutants)


class CrossCheck:
    """Loads each task and UP problem once and compares every plan of a case once."""

    def __init__(self, root: Path, validator: Any) -> None:
        self.root = root
        self.validator = validator
        self.reader = PDDLReader()
        self._cases: dict[tuple[str, str], CaseResult] = {}

    def case(self, domain: str, problem: str) -> CaseResult:
        key = (domain, problem)
        if key not in self._cases:
            self._cases[key] = self._run(domain, problem)
        return self._cases[key]

    def _run(self, domain: str, problem: str) -> CaseResult:
        domain_file, problem_file = ipc_problem_path(self.root, domain, problem)
        task = load_task(domain_file, problem_file)
        compiled = CompiledTask(task)
        up_problem = self.reader.parse_problem(str(domain_file), str(problem_file))
        up_objects = {o.name for o in up_problem.all_objects}
        missing = set(task.object_types) - up_objects
        assert not missing, f"UP renamed objects {sorted(missing)}; the comparison would be wrong"
        text = (PLANS / domain / f"{problem}.plan").read_text(encoding="utf-8")
        declared = parse_plan_text(text, "stored").declared_cost
        steps = read_steps(text)

        def compare(label: str, plan_steps: list[Step]) -> Comparison:
            body = plan_text(plan_steps)
            actions = compile_plan(compiled, parse_plan_text(body, label))
            strict = validate(compiled, actions, Semantics.STRICT)
            noop = validate(compiled, actions, Semantics.NOOP)
            result = self.validator.validate(
                up_problem, self.reader.parse_plan_string(up_problem, body)
            )
            up_valid = result.status == ValidationResultStatus.VALID
            metrics = result.metric_evaluations
            return Comparison(
                label=label,
                steps=len(plan_steps),
                up=up_valid,
                strict_is_valid=is_valid(compiled, actions, Semantics.STRICT),
                strict_validate=strict.valid,
                strict_first_failure=strict.first_failure.step if strict.first_failure else None,
                strict_reference=reference_run(task, plan_steps, strict=True),
                noop_is_valid=is_valid(compiled, actions, Semantics.NOOP),
                noop_validate=noop.valid,
                noop_steps=tuple(f.step for f in noop.noop_steps),
                noop_unmet_goals=frozenset(noop.unmet_goals),
                noop_reference=reference_run(task, plan_steps, strict=False),
                cost=strict.cost,
                up_cost=float(next(iter(metrics.values()))) if metrics else None,
            )

        def accepts(plan_steps: list[Step]) -> bool:
            try:
                check_plan(task, parse_plan_text(plan_text(plan_steps), "mutant"))
            except HelmError:
                return False
            return True

        stored = compare("stored plan", steps)
        seed = f"{domain}/{problem}"
        mutated = tuple(compare(label, m) for label, m in mutants(task, steps, seed, accepts))
        return CaseResult(stored, declared, mutated)


@pytest.fixture(scope="module")
def checker() -> Iterator[CrossCheck]:
    root = require_benchmarks()
    with PlanValidator(name="sequential_plan_validator") as validator:
        yield CrossCheck(root, validator)


@pytest.mark.parametrize(("domain", "problem"), CASES, ids=[f"{d}-{p}" for d, p in CASES])
def test_stored_plan_is_valid_with_declared_cost(
    checker: CrossCheck, domain: str, problem: str
) -> None:
    result = checker.case(domain, problem)
    stored = result.stored
    assert stored.up, "UP rejects the stored plan"
    assert (stored.strict_is_valid, stored.strict_validate) == (True, True)
    assert (stored.noop_is_valid, stored.noop_validate, stored.noop_steps) == (True, True, ())
    assert result.declared_cost is not None, "the stored plan has no '; cost = N' line"
    assert stored.cost == result.declared_cost
    if stored.up_cost is not None:  # domains with :action-costs; UP reports no metric otherwise
        assert stored.cost == stored.up_cost


@pytest.mark.parametrize(("domain", "problem"), CASES, ids=[f"{d}-{p}" for d, p in CASES])
def test_mutants_agree_with_unified_planning(
    checker: CrossCheck, domain: str, problem: str
) -> None:
    result = checker.case(domain, problem)
    assert len(result.mutants) >= 8
    mismatches = [m for c in result.mutants if (m := c.up_mismatch()) is not None]
    assert not mismatches, "\n".join(mismatches)
    for c in result.mutants:  # where both call a mutant valid, they must also agree on its cost
        if c.up and c.up_cost is not None:
            assert c.cost == c.up_cost, c.label


@pytest.mark.parametrize(("domain", "problem"), CASES, ids=[f"{d}-{p}" for d, p in CASES])
def test_mutants_agree_with_reference(checker: CrossCheck, domain: str, problem: str) -> None:
    result = checker.case(domain, problem)
    mismatches = [m for c in result.all for m in c.reference_mismatches()]
    assert not mismatches, "\n".join(mismatches)


def test_mutant_sets_can_fail(checker: CrossCheck) -> None:
    """Enough plans are compared, and the mutants are a mix, so the checks above can fail."""
    results = [checker.case(d, p) for d, p in CASES]
    compared = [c for r in results for c in r.all]
    mutated = [c for r in results for c in r.mutants]
    assert len(compared) >= MIN_COMPARED
    assert any(c.up for c in mutated), "no mutant is valid"
    assert any(not c.up for c in mutated), "no mutant is invalid"
    # both ways of failing occur: an inapplicable step, and all steps applicable but a goal unmet
    assert any(c.strict_first_failure is not None for c in mutated)
    assert any(not c.up and c.strict_first_failure is None for c in mutated)
    # and the noop semantics has steps to skip on some of them
    assert any(c.noop_steps for c in mutated)
