"""`helm-cli foils`: every foil is checked independently of the generator and of helm-cli's checker.

For each written foil file (read back with a parser written in the tests):

* **invalid in the robot's model**: under ``strict`` unified-planning's ``SequentialPlanValidator``
  rejects it (and the frozenset reference of ``test_up_crosscheck`` agrees); under ``noop`` that
  reference (lifted schemas, no CompiledTask) misses the goal;
* **valid in the chosen node**: a belief-tracking reference written here from the lifted schemas
  (sets of frozenset states, projection by predicate name, the "applied or not" choice of an
  uncertain step under ``noop``) reaches a goal state.

This runs on p01 of all five IPC domains under both semantics (perturbations of the stored Fast
Downward plans), on abstract plans (which need the planners extra), on the demo's custom lattice,
and the files must be byte-identical across PYTHONHASHSEED values in real processes.
"""

from __future__ import annotations

import importlib.util
import json
import os
import subprocess
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import pytest
from click.testing import CliRunner, Result
from conftest import PLANS, REPO, ipc_problem_path, require_benchmarks
from hypothesis import HealthCheck, assume, event, given, settings
from hypothesis import strategies as st
from strategies import RandomTask, random_tasks
from test_up_crosscheck import Step, plan_text, read_steps, reference_run

from helm_cli.abstraction.predicates import random_predicates
from helm_cli.cli.main import cli
from helm_cli.compiling.compiled import CompiledTask
from helm_cli.foils.generate import FoilGeneration, GenerationStatus, generate_foils, write_foils
from helm_cli.loading.load import load_task
from helm_cli.loading.plans import read_plan
from helm_cli.loading.task import AtomSchema, GroundAtom, Task
from helm_cli.semantics.abstract import AbstractChecker
from helm_cli.semantics.validation import Semantics, is_valid

HAS_FD = importlib.util.find_spec("up_fast_downward") is not None
needs_fd = pytest.mark.skipif(not HAS_FD, reason="planners extra (up-fast-downward) not installed")
P01 = {
    "barman": "pfile01-001",
    "rovers": "p01",
    "satellite": "p01-pfile1",
    "sokoban": "p01",
    "woodworking": "p01",
}
SEMANTICS = ("noop", "strict")
DEMO = (str(REPO / "domains" / "rover-battery.pddl"), str(REPO / "problems" / "rover-battery.pddl"))
DEMO_PLAN = str(REPO / "plans" / "rover-battery.plan")
DEMO_LATTICE = str(REPO / "domains" / "rover-battery-levels.toml")
MAX_SEARCH = 1 << 20


def run(*args: str | Path) -> Result:
    return CliRunner().invoke(cli, [str(a) for a in args])


def foils_json(*args: str | Path, code: int = 0) -> dict[str, Any]:
    result = run("foils", *args, "--json")
    assert result.exit_code == code, (result.exit_code, result.stdout, result.stderr)
    document: dict[str, Any] = json.loads(result.stdout)
    assert document["schema"] == "helm-cli/foils/1"
    return document


# independent references ----------------------------------------------------------------------


def _holds(task: Task, name: str, args: tuple[str, ...], state: frozenset[GroundAtom]) -> bool:
    schema = task.domain.actions[name]
    binding = {p.name: a for p, a in zip(schema.params, args, strict=True)}
    return all(
        ((lit.atom.predicate, *(binding.get(t, t) for t in lit.atom.args)) in state) == lit.positive
        for lit in schema.pre
    ) and all(
        (binding.get(e.left, e.left) == binding.get(e.right, e.right)) == e.positive
        for e in schema.equalities
    )


def abstract_valid(task: Task, steps: Sequence[Step], hidden: frozenset[str], strict: bool) -> bool:
    """Validity in M_Λ from the lifted schemas, literals over ``hidden`` dropped: a depth-first
    search over the resolutions of the uncertain steps ("applied" first), memoising the
    (step, state) pairs that cannot reach the goal; exact, and bounded by MAX_SEARCH."""

    def visible(atoms: frozenset[GroundAtom]) -> frozenset[GroundAtom]:
        return frozenset(a for a in atoms if a[0] not in hidden)

    projected = []
    for name, args in steps:
        schema = task.domain.actions[name]
        binding = {p.name: a for p, a in zip(schema.params, args, strict=True)}

        def ground(atom: AtomSchema, binding: dict[str, str] = binding) -> GroundAtom:
            return (atom.predicate, *(binding.get(t, t) for t in atom.args))

        pre = [(ground(lit.atom), lit.positive) for lit in schema.pre]
        known = tuple((a, positive) for a, positive in pre if a[0] not in hidden)
        equalities = all(
            (binding.get(e.left, e.left) == binding.get(e.right, e.right)) == e.positive
            for e in schema.equalities
        )
        projected.append(
            (
                equalities,
                known,
                len(known) < len(pre),
                visible(frozenset(ground(a) for a in schema.add)),
                visible(frozenset(ground(a) for a in schema.delete)),
            )
        )
    goal = [(a, positive) for a, positive in task.problem.goal if a[0] not in hidden]
    dead: set[tuple[int, frozenset[GroundAtom]]] = set()
    stack: list[tuple[int, frozenset[GroundAtom]]] = [(0, visible(frozenset(task.problem.init)))]
    while stack:
        assert len(dead) <= MAX_SEARCH, "the reference search is too large"
        index, state = stack.pop()
        if (index, state) in dead:
            continue
        dead.add((index, state))  # a visited pair that led to success would have returned
        if index == len(projected):
            if all((a in state) == positive for a, positive in goal):
                return True
            continue
        equalities, known, uncertain, add, delete = projected[index]
        if not (equalities and all((a in state) == positive for a, positive in known)):
            if not strict:
                stack.append((index + 1, state))
            continue
        if uncertain and not strict:
            stack.append((index + 1, state))  # not applied: explored after "applied"
        stack.append((index + 1, (state - delete) | add))
    return False


def up_rejects(domain: Path, problem: Path, plans: Sequence[Path]) -> list[bool]:
    from unified_planning.engines import ValidationResultStatus
    from unified_planning.io import PDDLReader
    from unified_planning.shortcuts import PlanValidator, get_environment

    get_environment().credits_stream = None
    reader = PDDLReader()
    up_problem = reader.parse_problem(str(domain), str(problem))
    with PlanValidator(name="sequential_plan_validator") as validator:
        return [
            validator.validate(up_problem, reader.parse_plan(up_problem, str(p))).status
            != ValidationResultStatus.VALID
            for p in plans
        ]


def check_foils_independently(
    domain: Path, problem: Path, paths: Sequence[Path], hidden: frozenset[str], semantics: str
) -> None:
    task = load_task(domain, problem)
    strict = semantics == "strict"
    texts = [p.read_text(encoding="utf-8") for p in paths]
    all_steps = [read_steps(t) for t in texts]
    assert len({plan_text(s) for s in all_steps}) == len(paths), "foils are not distinct"
    for path, text, steps in zip(paths, texts, all_steps, strict=True):
        header = [line for line in text.splitlines() if line.startswith(";")]
        assert header and text.startswith(header[0]), f"{path}: no comment header first"
        assert any(line.startswith("; generator: ") for line in header)
        assert any(line.startswith("; source: ") for line in header)
        assert steps, f"{path}: an empty foil"
        assert not reference_run(task, steps, strict).valid, f"{path} is valid concretely"
        assert abstract_valid(task, steps, hidden, strict), f"{path} is invalid in the node"
    if strict:
        assert all(up_rejects(domain, problem, paths)), "UP accepts a foil"


# perturbations on every IPC domain, both semantics ---------------------------------------------


def _half(task: Task) -> frozenset[str]:
    return frozenset(random_predicates(task.domain, 0.5, 0))


@pytest.mark.parametrize("semantics", SEMANTICS)
@pytest.mark.parametrize("domain", sorted(P01))
def test_perturbed_foils_checked_independently(domain: str, semantics: str, tmp_path: Path) -> None:
    domain_file, problem_file = ipc_problem_path(require_benchmarks(), domain, P01[domain])
    robot = PLANS / domain / f"{P01[domain]}.plan"
    out = tmp_path / "foils"
    args = (domain_file, problem_file, "--plan", robot, "--abstract-random", "0.5")
    document = foils_json(
        *args, "--seed", "0", "-n", "4", "--out", out, "--generator", "perturb",
        "--semantics", semantics,
    )  # fmt: skip
    assert document["kept"] == 4 and document["status"] == "complete"
    assert document["tried"] >= document["kept"]
    rejected = sum(document["rejected"][k] for k in ("valid_in_concrete", "invalid_in_node"))
    assert document["tried"] == document["kept"] + rejected + document["rejected"]["undecided"]
    paths = sorted(out.glob("foil-*.plan"))
    assert [p.name for p in paths] == [f"foil-00{i}.plan" for i in range(1, 5)]
    assert [f["file"] for f in document["foils"]] == [str(p) for p in paths]
    task = load_task(domain_file, problem_file)
    hidden = _half(task)
    assert set(document["node"]["unknown"]) == hidden
    check_foils_independently(domain_file, problem_file, paths, hidden, semantics)
    robot_steps = read_steps(robot.read_text(encoding="utf-8"))
    for path in paths:
        assert read_steps(path.read_text(encoding="utf-8")) != robot_steps


@pytest.mark.parametrize("semantics", SEMANTICS)
def test_custom_lattice_level(semantics: str, tmp_path: Path) -> None:
    """Foils valid for the 'operator' level, and by default for the most abstract level.

    Under strict semantics only dropping the recharge step survives (every other perturbation of
    the 5-step plan breaks a precondition the user knows), so one foil is asked for there."""
    n = 2 if semantics == "noop" else 1
    base = (*DEMO, "--plan", DEMO_PLAN, "--lattice", DEMO_LATTICE, "--generator", "perturb")
    for level, expected in (("operator", {"battery_level_above_75_perc"}), (None, None)):
        out = tmp_path / (level or "default")
        extra = ("--level", level) if level else ()
        document = foils_json(*base, *extra, "-n", str(n), "--out", out, "--semantics", semantics)
        hidden = frozenset(document["node"]["unknown"])
        if expected is not None:
            assert hidden == expected and document["node"]["name"] == "operator"
        else:
            assert document["node"]["name"] == "lay-user" and len(hidden) == 5
        paths = sorted(out.glob("foil-*.plan"))
        assert len(paths) == document["kept"] == n
        check_foils_independently(Path(DEMO[0]), Path(DEMO[1]), paths, hidden, semantics)


def test_fewer_than_n_exits_1_and_writes_what_it_found(tmp_path: Path) -> None:
    out = tmp_path / "foils"
    args = (*DEMO, "--plan", DEMO_PLAN, "--generator", "perturb", "-n", "200", "--out", out)
    document = foils_json(*args, code=1)
    assert document["status"] == "short" and 0 < document["kept"] < 200
    assert len(list(out.glob("foil-*.plan"))) == document["kept"]
    result = run("foils", *args)
    assert result.exit_code == 1
    assert f"found only {document['kept']} of 200 foils" in result.stdout


def test_bad_inputs_exit_2(tmp_path: Path) -> None:
    out = tmp_path / "foils"
    cases = [
        (("--plan", DEMO_PLAN, "--level", "operator"), "--level needs --lattice"),
        (("--plan", DEMO_PLAN, "--lattice", DEMO_LATTICE, "--level", "nobody"), "no level"),
        (("--plan", str(REPO / "foils" / "rover-battery-direct.plan")), "is invalid"),
        (("--plan", DEMO_PLAN, "--abstract", "no_such_predicate"), "unknown predicate"),
    ]
    for extra, message in cases:
        result = run("foils", *DEMO, *extra, "-n", "2", "--out", out, "--generator", "perturb")
        assert result.exit_code == 2, (extra, result.stdout, result.stderr)
        assert result.stderr.startswith("error: ") and message in result.stderr
        assert "Traceback" not in result.stderr
    result = run("foils", *DEMO, "--plan", DEMO_PLAN, "-n", "2", "--out", out, "--generator", "x")
    assert result.exit_code == 2


# the library API the bench uses ----------------------------------------------------------------


def _generate(seed: int, generator: str = "perturb", n: int = 3) -> FoilGeneration:
    compiled = CompiledTask(load_task(*DEMO))
    checker = AbstractChecker(compiled, Semantics.NOOP)
    node = compiled.predicate_mask(compiled.predicates)
    return generate_foils(compiled, read_plan(DEMO_PLAN), checker, node, n, seed, generator)


def test_api_is_seeded_and_writes_numbered_files(tmp_path: Path) -> None:
    first, again = _generate(1), _generate(1)
    assert [f.text() for f in first.foils] == [f.text() for f in again.foils]
    others = [_generate(seed) for seed in range(2, 8)]
    assert any([f.steps for f in o.foils] != [f.steps for f in first.foils] for o in others)
    assert first.status is GenerationStatus.COMPLETE and first.kept == 3
    assert first.tried >= first.kept
    paths = write_foils(first, tmp_path)
    assert [p.name for p in paths] == ["foil-001.plan", "foil-002.plan", "foil-003.plan"]
    assert paths[0].read_text(encoding="utf-8") == first.foils[0].text()


def test_api_rejects_unknown_generator_and_missing_plan() -> None:
    from helm_cli.errors import OptionError

    compiled = CompiledTask(load_task(*DEMO))
    checker = AbstractChecker(compiled, Semantics.NOOP)
    with pytest.raises(OptionError, match="unknown foil generator"):
        generate_foils(compiled, read_plan(DEMO_PLAN), checker, 1, 2, 0, "nope")
    with pytest.raises(OptionError, match="needs the robot's plan"):
        generate_foils(compiled, None, checker, 1, 2, 0, "perturb")


# a property on random STRIPS tasks ---------------------------------------------------------------


def _is_perturbation(robot: list[Step], foil: list[Step], operation: str) -> bool:
    """What each operation may do to the robot's plan, decided from the two step lists only."""
    n = len(robot)
    if operation in ("drop-step", "drop-block"):
        sizes = [1] if operation == "drop-step" else range(2, n)
        return any(
            robot[:i] + robot[i + size :] == foil for size in sizes for i in range(n - size + 1)
        )
    if operation == "swap-steps":
        return any(
            [*robot[:i], robot[j], *robot[i + 1 : j], robot[i], *robot[j + 1 :]] == foil
            for i in range(n)
            for j in range(i + 1, n)
        )
    for i in range(n):
        rest = robot[:i] + robot[i + 1 :]
        if any([*rest[:j], robot[i], *rest[j:]] == foil for j in range(n)):
            return True
    return False


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.filter_too_much])
@given(
    random_tasks(),
    st.lists(st.integers(0, 1000), min_size=2, max_size=8),
    st.integers(0, 15) | st.just(-1),  # -1: every predicate unknown
    st.sampled_from(SEMANTICS),
    st.integers(0, 99),
)
def test_random_tasks_foils_are_perturbations_invalid_below_valid_at_node(
    random_task: RandomTask, indices: list[int], node_bits: int, semantics: str, seed: int
) -> None:
    compiled = random_task.compiled()
    robot = random_task.plan(compiled, indices)
    mode = Semantics(semantics)
    # the robot's plan must matter: valid, while doing nothing is not
    assume(is_valid(compiled, robot, mode) and not is_valid(compiled, (), mode))
    node = node_bits & ((1 << len(compiled.predicates)) - 1)
    checker = AbstractChecker(compiled, mode)
    generation = generate_foils(compiled, robot, checker, node, 3, seed, "perturb")
    again = generate_foils(compiled, robot, checker, node, 3, seed, "perturb")
    assert [f.text() for f in generation.foils] == [f.text() for f in again.foils]
    task = random_task.task
    robot_steps = [(a.name, a.args) for a in robot]
    hidden = frozenset(compiled.predicate_names(node))
    seen = set()
    for foil in generation.foils:
        steps = [(a.name, a.args) for a in foil.actions]
        assert foil.steps == tuple(plan_text([s]).strip() for s in steps)
        assert _is_perturbation(robot_steps, steps, foil.operation), foil.source
        assert not reference_run(task, steps, mode is Semantics.STRICT).valid
        assert abstract_valid(task, steps, hidden, mode is Semantics.STRICT)
        seen.add(tuple(steps))
    event(f"kept {generation.kept}")
    assert len(seen) == generation.kept <= 3
    assert generation.tried >= generation.kept


# abstract plans and mixed (Fast Downward) -------------------------------------------------------


@needs_fd
@pytest.mark.parametrize(
    ("domain", "semantics"),
    [
        ("rovers", "noop"),
        ("rovers", "strict"),
        ("satellite", "strict"),
        ("barman", "noop"),
        ("woodworking", "noop"),
    ],
)
def test_abstract_plan_foils_checked_independently(
    domain: str, semantics: str, tmp_path: Path
) -> None:
    """Sokoban is left out here (perturbations cover it): lama-first runs out of its 5 s on
    several of its abstract projections, which would make this test slow."""
    domain_file, problem_file = ipc_problem_path(require_benchmarks(), domain, P01[domain])
    out = tmp_path / "foils"
    document = foils_json(
        domain_file, problem_file, "--abstract-random", "0.5", "-n", "2", "--out", out,
        "--generator", "abstract-plan", "--semantics", semantics,
    )  # fmt: skip
    assert document["kept"] == 2
    assert all(f["generator"] == "abstract-plan" for f in document["foils"])
    assert document["robot_plan"] is None  # abstract plans need no robot plan
    task = load_task(domain_file, problem_file)
    hidden = _half(task)
    for foil in document["foils"]:  # planned in a sub-model of the node
        assert set(foil["made_in"]) <= hidden
    paths = sorted(out.glob("foil-*.plan"))
    check_foils_independently(domain_file, problem_file, paths, hidden, semantics)


def _run_foils_process(args: Sequence[str], hash_seed: str) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "PYTHONHASHSEED": hash_seed}
    return subprocess.run(
        [sys.executable, "-m", "helm_cli", "foils", *args],
        capture_output=True,
        text=True,
        cwd=REPO,
        env=env,
        timeout=300,
        check=False,
    )


def _outputs(out: Path) -> list[tuple[str, str]]:
    # the headers name the robot plan's path, which is in each run's own folder
    return [
        (f.name, f.read_text(encoding="utf-8").replace(str(out), "OUT"))
        for f in sorted(out.iterdir())
    ]


def test_perturb_byte_identical_across_hash_seeds(tmp_path: Path) -> None:
    domain_file, problem_file = ipc_problem_path(require_benchmarks(), "barman", "pfile01-001")
    robot = PLANS / "barman" / "pfile01-001.plan"
    contents = []
    for hash_seed in ("0", "1", "4242"):
        out = tmp_path / f"h{hash_seed}"
        args = [str(domain_file), str(problem_file), "--plan", str(robot), "--seed", "9"]
        args += ["--abstract-random", "0.5", "--generator", "perturb", "-n", "4"]
        result = _run_foils_process([*args, "--out", str(out)], hash_seed)
        assert result.returncode == 0, result.stderr
        contents.append(_outputs(out))
    assert len(contents[0]) == 4
    assert contents[0] == contents[1] == contents[2]


@needs_fd
def test_mixed_byte_identical_across_hash_seeds(tmp_path: Path) -> None:
    """Mixed generation, with the robot's plan made by Fast Downward, in real processes."""
    domain_file, problem_file = ipc_problem_path(require_benchmarks(), "rovers", "p01")
    contents = []
    for hash_seed in ("0", "4242"):
        out = tmp_path / f"h{hash_seed}"
        args = [str(domain_file), str(problem_file), "--abstract-random", "0.5", "--seed", "3"]
        result = _run_foils_process([*args, "-n", "3", "--out", str(out)], hash_seed)
        assert result.returncode == 0, result.stderr
        assert (out / "robot.plan").is_file()
        contents.append(_outputs(out))
    assert contents[0] == contents[1]
    generators = {
        line for _, text in contents[0] for line in text.splitlines() if "; generator:" in line
    }
    assert any("perturb" in g for g in generators) and any("abstract-plan" in g for g in generators)
