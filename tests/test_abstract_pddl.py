"""Abstract models written as PDDL (`helm-cli abstract`, :func:`write_abstract`), read back.

The written files must parse with the `pddl` library, and under ``strict`` with unified-planning
too. Under ``noop`` an uncertain action (one whose precondition mentions a dropped predicate)
gets the all-or-nothing FOND effect ``(oneof (and EFFECTS) (and))`` and the domain requires
``:non-deterministic``.

Round trips: the written model of node ``Λ`` re-loaded with helm-cli's loader must decide every
plan as :class:`AbstractChecker` decides it in ``M_Λ`` of the original task. Under ``strict`` the
re-loaded task is a plain classical task, so its concrete strict validation
(:func:`is_valid`) is the comparison; under ``noop`` it is FOND, loaded with
``allow_nondeterministic=True``, and :class:`AbstractChecker` at its own ``Λ = ∅`` is compared.
Plans are compiled separately in each task. Inputs: random small STRIPS tasks (Hypothesis), and
the first problem of each IPC domain with a seeded random half of its predicates dropped, its
stored plan and simple mutants of it; the strict files and plans are also given to
unified-planning's validator.
"""

from __future__ import annotations

import dataclasses
import json
import random
import re
from collections.abc import Iterator, Sequence
from functools import cache
from pathlib import Path
from typing import Any

import pddl
import pytest
from click.testing import CliRunner, Result
from conftest import DATA, PLANS, benchmarks_root, ipc_problem_path, require_benchmarks
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st
from pddl.requirements import Requirements
from strategies import OBJECTS, RandomTask, plans, random_tasks
from unified_planning.engines import ValidationResultStatus
from unified_planning.io import PDDLReader
from unified_planning.shortcuts import PlanValidator, get_environment

from helm_cli.abstraction.writer import AbstractFiles, write_abstract
from helm_cli.cli.main import cli
from helm_cli.compiling.compiled import CompiledTask, GroundAction, compile_plan
from helm_cli.errors import UnsupportedError
from helm_cli.loading.load import load_task
from helm_cli.loading.plans import Plan, PlanStep, parse_plan_text
from helm_cli.loading.task import Task
from helm_cli.semantics.abstract import AbstractChecker, Verdict
from helm_cli.semantics.validation import Semantics, is_valid

get_environment().credits_stream = None

LATTICE = DATA / "lattice"
Step = tuple[str, tuple[str, ...]]
IPC_FIRST = [
    ("barman", "pfile01-001"),
    ("rovers", "p01"),
    ("satellite", "p01-pfile1"),
    ("sokoban", "p01"),
    ("woodworking", "p01"),
]
ROVERS_HIDDEN = ("calibrated", "have_soil_analysis")


# helpers -------------------------------------------------------------------------------------


def run(*args: str | Path) -> Result:
    return CliRunner().invoke(cli, ["abstract", *map(str, args)])


def write_files(files: AbstractFiles, folder: Path) -> tuple[Path, Path]:
    folder.mkdir(parents=True, exist_ok=True)
    domain, problem = folder / "domain.pddl", folder / "problem.pddl"
    domain.write_text(files.domain, encoding="utf-8")
    problem.write_text(files.problem, encoding="utf-8")
    return domain, problem


def compile_steps(compiled: CompiledTask, steps: Sequence[Step]) -> tuple[GroundAction, ...]:
    plan = Plan("plan", tuple(PlanStep(n, a, i, 1) for i, (n, a) in enumerate(steps, start=1)))
    return compile_plan(compiled, plan)


def read_steps(path: Path) -> list[Step]:
    return [(s.name, s.args) for s in parse_plan_text(path.read_text(), str(path)).steps]


def plan_text(steps: Sequence[Step]) -> str:
    return "".join("(" + " ".join((name, *args)) + ")\n" for name, args in steps)


def uncertain_by_schema(task: Task, hidden: Sequence[str]) -> list[str]:
    """Actions whose lifted precondition mentions a dropped predicate (computed here)."""
    return [
        name
        for name, schema in task.domain.actions.items()
        if any(lit.atom.predicate in hidden for lit in schema.pre)
    ]


def action_blocks(text: str) -> dict[str, str]:
    """The text of each ``(:action NAME ...)`` of a written domain, up to the next action."""
    parts = re.split(r"(?=\(:action\s)", text)
    blocks = {}
    for part in parts[1:]:
        match = re.match(r"\(:action\s+(\S+)", part)
        assert match is not None
        blocks[match[1]] = part
    return blocks


_ONEOF = re.compile(r"\(oneof\s*\(and\b(?:[^()]|\([^()]*\)|\(not\s*\([^()]*\)\))*\)\s*\(and\)\)")


@pytest.fixture
def rovers(ipc: Path) -> tuple[Path, Path]:
    return ipc_problem_path(ipc, "rovers", "p01")


# `helm-cli abstract` ---------------------------------------------------------------------------


def check_written(
    result: Result,
    out: Path,
    task: Task,
    hidden: Sequence[str],
    semantics: str,
) -> tuple[Any, Any]:
    assert result.exit_code == 0, result.output
    doc = json.loads(result.stdout)
    assert doc["schema"] == "helm-cli/abstract/1"
    assert doc["semantics"] == semantics
    assert sorted(doc["unknown"]) == sorted(hidden)
    expected_uncertain = uncertain_by_schema(task, hidden)
    assert expected_uncertain  # the chosen nodes make something uncertain
    assert sorted(doc["uncertain_actions"]) == sorted(expected_uncertain)
    domain_path, problem_path = out / "domain.pddl", out / "problem.pddl"
    assert Path(doc["domain"]) == domain_path and Path(doc["problem"]) == problem_path
    domain = pddl.parse_domain(domain_path)
    problem = pddl.parse_problem(problem_path)
    declared = {str(p.name) for p in domain.predicates}
    assert declared == set(task.domain.predicates) - set(hidden)
    assert {str(a.name) for a in domain.actions} == set(task.domain.actions)
    assert str(problem.domain_name) == str(domain.name)
    # nothing over a dropped predicate is left, outside the header comment
    code = "\n".join(line.split(";")[0] for line in domain_path.read_text().splitlines())
    code += "\n".join(line.split(";")[0] for line in problem_path.read_text().splitlines())
    for name in hidden:
        assert not re.search(rf"\({re.escape(name)}[\s)]", code), name
    blocks = action_blocks(domain_path.read_text())
    if semantics == "noop":
        assert Requirements.NON_DETERMINISTIC in domain.requirements
        for name, block in blocks.items():
            has_oneof = "(oneof" in block
            assert has_oneof == (name in expected_uncertain), name
            if has_oneof:
                assert _ONEOF.search(block), block
    else:
        assert Requirements.NON_DETERMINISTIC not in domain.requirements
        assert "oneof" not in domain_path.read_text()
        up = PDDLReader().parse_problem(str(domain_path), str(problem_path))
        assert {a.name for a in up.actions} == set(task.domain.actions)
        assert not any(f.name in hidden for f in up.fluents)
    return domain, problem


@pytest.mark.parametrize("semantics", ["noop", "strict"])
def test_abstract_node(rovers: tuple[Path, Path], tmp_path: Path, semantics: str) -> None:
    out = tmp_path / "out"
    result = run(
        *rovers, "--node", ",".join(ROVERS_HIDDEN), "--out", out, "--semantics", semantics, "--json"
    )
    check_written(result, out, load_task(*rovers), ROVERS_HIDDEN, semantics)


@pytest.mark.parametrize("semantics", ["noop", "strict"])
def test_abstract_level(rovers: tuple[Path, Path], tmp_path: Path, semantics: str) -> None:
    out = tmp_path / "nested" / "out"  # created with its parents
    result = run(
        *rovers,
        "--level",
        "image_novice",
        "--lattice",
        LATTICE / "rovers-levels.toml",
        "--out",
        out,
        "--semantics",
        semantics,
        "--json",
    )
    hidden = ("have_image", "have_soil_analysis")  # [levels.image_novice] in the TOML file
    check_written(result, out, load_task(*rovers), hidden, semantics)


def test_abstract_text_output(rovers: tuple[Path, Path], tmp_path: Path) -> None:
    result = run(*rovers, "--node", "calibrated", "--out", tmp_path)
    assert result.exit_code == 0, result.output
    assert str(tmp_path / "domain.pddl") in result.stdout
    assert "take_image" in result.stdout  # the one uncertain action
    assert "calibrated" in result.stdout


@pytest.mark.parametrize(
    ("options", "needle"),
    [
        (["--node", "calibrated,teleported"], "teleported"),
        (["--node", "calibrated", "--level", "camera"], "--node"),
        ([], "--node"),
        (["--level", "camera"], "--lattice"),
        (["--level", "wizard", "--lattice", str(LATTICE / "rovers-levels.toml")], "camera"),
    ],
)
def test_abstract_bad_options(
    rovers: tuple[Path, Path], tmp_path: Path, options: list[str], needle: str
) -> None:
    result = run(*rovers, *options, "--out", tmp_path / "out")
    assert result.exit_code == 2, result.output
    assert needle in result.stderr
    assert not (tmp_path / "out" / "domain.pddl").exists()


def test_fond_domain_is_refused_by_default(rovers: tuple[Path, Path], tmp_path: Path) -> None:
    """Plain loading (so `helm-cli validate`) refuses FOND; allow_nondeterministic reads it.

    When validate grows a way to read FOND abstractions, this test is the one to change.
    """
    out = tmp_path / "fond"
    assert run(*rovers, "--node", "calibrated", "--out", out).exit_code == 0
    domain, problem = out / "domain.pddl", out / "problem.pddl"
    with pytest.raises(UnsupportedError) as raised:
        load_task(domain, problem)
    assert ":non-deterministic" in str(raised.value)
    result = CliRunner().invoke(
        cli, ["validate", str(domain), str(problem), str(PLANS / "rovers" / "p01.plan")]
    )
    assert result.exit_code == 2, result.output
    assert ":non-deterministic" in result.stderr
    assert str(domain) in result.stderr
    task = load_task(domain, problem, allow_nondeterministic=True)
    assert [a.name for a in task.domain.actions.values() if a.nondeterministic] == ["take_image"]


def test_noop_node_without_uncertain_actions_is_classical(
    rovers: tuple[Path, Path], tmp_path: Path
) -> None:
    # communicated_image_data occurs only in effects and the goal: nothing becomes uncertain
    result = run(*rovers, "--node", "communicated_image_data", "--out", tmp_path, "--json")
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout)["uncertain_actions"] == []
    text = (tmp_path / "domain.pddl").read_text()
    assert "oneof" not in text and ":non-deterministic" not in text
    load_task(tmp_path / "domain.pddl", tmp_path / "problem.pddl")  # the default loader reads it


@pytest.mark.parametrize("semantics", list(Semantics))
def test_top_of_the_complete_lattice_is_readable(tmp_path: Path, semantics: Semantics) -> None:
    task = load_task(
        DATA / "lattice" / "additivity" / "domain.pddl",
        DATA / "lattice" / "additivity" / "problem.pddl",
    )
    files = write_abstract(task, list(task.domain.predicates), semantics, "top")
    paths = write_files(files, tmp_path)
    pddl.parse_domain(paths[0])
    abstract = load_task(*paths, allow_nondeterministic=True)
    assert not abstract.domain.predicates


# round trips: random tasks -----------------------------------------------------------------------


def pddl_ready(task: Task) -> Task:
    """The random task with its objects as domain constants: its schemas (and equalities) name
    them, which PDDL allows for constants only."""
    domain = dataclasses.replace(task.domain, constants=dict.fromkeys(OBJECTS, "object"))
    return Task(domain, task.problem)


def decided(check: Any) -> bool:
    assert check.verdict is not Verdict.UNDECIDED, check
    return bool(check.valid)


# each example loads three written files; the loader builds a fresh `pddl` parser every time
# (about 0.1 s each), which is what keeps this example count low
@settings(
    max_examples=30,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)
@given(random_tasks(), st.lists(plans, min_size=4, max_size=10), st.data())
def test_round_trip_on_random_tasks(
    tmp_path: Path, rt: RandomTask, plan_indices: list[list[int]], data: st.DataObject
) -> None:
    folder = tmp_path / "rt"
    original = load_task(
        *write_files(write_abstract(pddl_ready(rt.task), [], Semantics.STRICT, "c"), folder / "c")
    )
    names = sorted(original.domain.predicates)
    # at most all but one: dropping every predicate is test_top_of_the_complete_lattice_is_readable
    size = len(names) - 1
    hidden = data.draw(
        st.lists(st.sampled_from(names), unique=True, min_size=min(1, size), max_size=size),
        label="hidden",
    )
    step_lists = [[rt.ground[i % len(rt.ground)] for i in indices] for indices in plan_indices]
    compiled = CompiledTask(original)
    lam = compiled.predicate_mask(hidden)
    random_compiled = CompiledTask(rt.task)
    for semantics in Semantics:
        files = write_abstract(original, hidden, semantics, "node")
        assert sorted(files.uncertain_actions) == sorted(uncertain_by_schema(original, hidden))
        paths = write_files(files, folder / semantics.value)
        abstract = load_task(*paths, allow_nondeterministic=semantics is Semantics.NOOP)
        assert set(abstract.domain.predicates) == set(names) - set(hidden)
        abstract_compiled = CompiledTask(abstract)
        checker = AbstractChecker(compiled, semantics, conflict_budget=0)
        random_checker = AbstractChecker(random_compiled, semantics, conflict_budget=0)
        reloaded = AbstractChecker(abstract_compiled, semantics, conflict_budget=0)
        for steps in step_lists:
            expected = decided(checker.check(compile_steps(compiled, steps), lam))
            # the loaded concrete task is the random task
            random_lam = random_compiled.predicate_mask(hidden)
            assert (
                decided(random_checker.check(compile_steps(random_compiled, steps), random_lam))
                == expected
            )
            actions = compile_steps(abstract_compiled, steps)
            if semantics is Semantics.STRICT:
                assert is_valid(abstract_compiled, actions, semantics) == expected, hidden
            else:
                event(f"noop: {'some' if files.uncertain_actions else 'no'} uncertain action")
                assert decided(reloaded.check(actions, 0)) == expected, hidden


# round trips: IPC domains ------------------------------------------------------------------------


@cache
def ipc_task(domain: str, problem: str) -> Task:
    return load_task(*ipc_problem_path(require_benchmarks(), domain, problem))


def dropped_half(task: Task, seed: int) -> list[str]:
    names = sorted(task.domain.predicates)
    return sorted(random.Random(f"{task.domain.name}/{seed}").sample(names, len(names) // 2))


def mutants(steps: list[Step], seed: int) -> Iterator[tuple[str, list[Step]]]:
    """The plan, drops of a step, swaps of neighbours, and a reversed prefix."""
    yield "stored", steps
    rng = random.Random(seed)
    n = len(steps)
    for k in sorted({0, n - 1, *rng.sample(range(n), min(n, 4))}):
        yield f"drop {k + 1}", steps[:k] + steps[k + 1 :]
    for k in sorted(rng.sample(range(n - 1), min(n - 1, 4))):
        if steps[k] != steps[k + 1]:
            yield f"swap {k + 1}", [*steps[:k], steps[k + 1], steps[k], *steps[k + 2 :]]
    half = n // 2
    yield "reversed first half", steps[:half][::-1] + steps[half:]
    yield "second half only", steps[half:]


@pytest.mark.parametrize("seed", [0, 1])
@pytest.mark.parametrize(("domain", "problem"), IPC_FIRST)
def test_round_trip_on_ipc(tmp_path: Path, domain: str, problem: str, seed: int) -> None:
    original = ipc_task(domain, problem)
    hidden = dropped_half(original, seed)
    steps = read_steps(PLANS / domain / f"{problem}.plan")
    compiled = CompiledTask(original)
    lam = compiled.predicate_mask(hidden)
    outcomes: dict[Semantics, set[bool]] = {}
    for semantics in Semantics:
        files = write_abstract(original, hidden, semantics, f"seed {seed}")
        paths = write_files(files, tmp_path / semantics.value)
        pddl.parse_domain(paths[0])
        pddl.parse_problem(paths[1])
        abstract = load_task(*paths, allow_nondeterministic=semantics is Semantics.NOOP)
        abstract_compiled = CompiledTask(abstract)
        checker = AbstractChecker(compiled, semantics, conflict_budget=0)
        reloaded = AbstractChecker(abstract_compiled, semantics, conflict_budget=0)
        seen = outcomes.setdefault(semantics, set())
        for label, mutant in mutants(steps, seed):
            expected = decided(checker.check(compile_steps(compiled, mutant), lam))
            actions = compile_steps(abstract_compiled, mutant)
            if semantics is Semantics.STRICT:
                got = is_valid(abstract_compiled, actions, semantics)
            else:
                got = decided(reloaded.check(actions, 0))
            assert got == expected, (semantics.value, label, hidden)
            seen.add(expected)
            if label == "stored":
                assert expected  # the robot's plan is valid in every model
    assert outcomes[Semantics.NOOP] and outcomes[Semantics.STRICT]


# strict abstract files against unified-planning's validator ------------------------------------


@pytest.fixture(scope="module")
def up_validator() -> Iterator[Any]:
    with PlanValidator(name="sequential_plan_validator") as validator:
        yield validator


@pytest.mark.filterwarnings("ignore:We cannot establish whether:UserWarning")
@pytest.mark.skipif(
    not (benchmarks_root() / "rovers" / "domain.pddl").is_file(), reason="IPC benchmarks absent"
)
@pytest.mark.parametrize(("domain", "problem"), IPC_FIRST)
def test_strict_abstract_files_agree_with_unified_planning(
    tmp_path: Path, up_validator: Any, domain: str, problem: str
) -> None:
    original = ipc_task(domain, problem)
    hidden = dropped_half(original, 0)
    compiled = CompiledTask(original)
    lam = compiled.predicate_mask(hidden)
    checker = AbstractChecker(compiled, Semantics.STRICT)
    domain_path, problem_path = write_files(
        write_abstract(original, hidden, Semantics.STRICT, "seed 0"), tmp_path
    )
    reader = PDDLReader()
    up_problem = reader.parse_problem(str(domain_path), str(problem_path))
    steps = read_steps(PLANS / domain / f"{problem}.plan")
    verdicts = set()
    for label, mutant in list(mutants(steps, 0))[:6]:
        expected = decided(checker.check(compile_steps(compiled, mutant), lam))
        up_plan = reader.parse_plan_string(up_problem, plan_text(mutant))
        status = up_validator.validate(up_problem, up_plan).status
        assert (status == ValidationResultStatus.VALID) == expected, (label, hidden)
        verdicts.add(expected)
    assert True in verdicts
