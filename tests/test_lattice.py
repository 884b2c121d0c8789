"""`helm-cli lattice`: ℙ options, custom lattices, the validity table, 𝕄_min and DOT output.

SEMANTICS.md §3 is the contract: ℙ comes from ``--abstract``, ``--abstract-file``,
``--abstract-random`` (seeded) or a lattice file; the complete lattice is never materialised; foils
valid in the robot's model or in no node are reported per foil and left out; 𝕄_min is the set of
maximal consistent nodes. IPC rovers p01 (skipped when the benchmarks are absent) and the small
domains under tests/data/lattice are the inputs. Expected answers are derived by hand in the
comments, or computed here by brute force over the levels with :class:`AbstractChecker`.
"""

from __future__ import annotations

import functools
import itertools
import json
import operator
import os
import random
import re
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
from click.testing import CliRunner, Result
from conftest import DATA, PLANS, REPO, ipc_problem_path
from hypothesis import given, settings
from hypothesis import strategies as st
from strategies import RandomTask, plans, random_tasks

from helm_cli.abstraction.consistency import Foil, FoilStatus, minimal_abstraction_set
from helm_cli.abstraction.lattice import Lattice, Level, read_lattice
from helm_cli.cli.main import cli
from helm_cli.compiling.compiled import CompiledTask, compile_plan
from helm_cli.loading.load import load_task
from helm_cli.loading.plans import read_plan
from helm_cli.semantics.abstract import AbstractChecker, Verdict
from helm_cli.semantics.validation import Semantics

LATTICE = DATA / "lattice"
ADDITIVITY = LATTICE / "additivity"
ROVERS_PLAN = PLANS / "rovers" / "p01.plan"
ROVERS_PREDICATES = 25


def run(*args: str | Path) -> Result:
    return CliRunner().invoke(cli, ["lattice", *map(str, args)])


def run_json(*args: str | Path, code: int | None = None) -> dict[str, Any]:
    result = run(*args, "--json")
    if code is not None:
        assert result.exit_code == code, result.output
    else:
        assert result.exit_code in (0, 1), result.output
    doc: dict[str, Any] = json.loads(result.stdout)
    assert doc["schema"] == "helm-cli/lattice/1"
    return doc


def table(doc: dict[str, Any], foil: str | Path) -> dict[frozenset[str], dict[str, str]]:
    """Validity rows keyed by the set of dropped predicates (ℙ's order is not part of this)."""
    rows = {frozenset(row["unknown"]): row["foils"][str(foil)] for row in doc["validity"]}
    assert len(rows) == len(doc["validity"])
    return rows


def foil_status(doc: dict[str, Any]) -> dict[str, tuple[str, str]]:
    return {f["foil"]: (f["status"], f["reason"]) for f in doc["foils"]}


def plan_lines(path: Path) -> list[str]:
    return [line for line in path.read_text().splitlines() if line.strip().startswith("(")]


def write_plan(path: Path, steps: list[str]) -> Path:
    path.write_text("\n".join(steps) + "\n", encoding="utf-8")
    return path


def helm_process(*args: str | Path, hash_seed: str) -> dict[str, Any]:
    """``helm-cli ... --json`` in a fresh interpreter with the given PYTHONHASHSEED."""
    out = subprocess.run(
        [sys.executable, "-m", "helm_cli", *map(str, args), "--json"],
        capture_output=True,
        text=True,
        env={**os.environ, "PYTHONHASHSEED": hash_seed},
        cwd=REPO,
        check=False,
    )
    assert out.returncode == 0, out.stderr
    doc: dict[str, Any] = json.loads(out.stdout)
    return doc


@pytest.fixture
def rovers(ipc: Path) -> tuple[Path, Path]:
    return ipc_problem_path(ipc, "rovers", "p01")


@pytest.fixture
def nocal(tmp_path: Path) -> Path:
    """The robot's rovers p01 plan with its calibrate steps deleted."""
    steps = [s for s in plan_lines(ROVERS_PLAN) if not s.startswith("(calibrate")]
    assert len(steps) < len(plan_lines(ROVERS_PLAN))
    return write_plan(tmp_path / "nocal.plan", steps)


def rovers_names(domain: Path, problem: Path) -> tuple[str, ...]:
    return load_task(domain, problem).domain.predicate_order


# rovers p01: the robot's plan and a foil without calibration ---------------------------------


@pytest.mark.parametrize("semantics", ["noop", "strict"])
def test_robot_plan_is_valid_in_every_listed_node(
    rovers: tuple[Path, Path], semantics: str
) -> None:
    doc = run_json(*rovers, ROVERS_PLAN, "--semantics", semantics, code=1)
    assert doc["semantics"] == semantics
    assert len(doc["predicates"]) == ROVERS_PREDICATES  # ℙ: every predicate by default
    assert doc["lattice"] == {
        "kind": "complete",
        "size": 2**ROVERS_PREDICATES,
        "listed": False,
        "warnings": [],
    }
    rows = table(doc, ROVERS_PLAN)
    # the summary: the robot's model, the top, and the top minus each predicate
    every = frozenset(p["name"] for p in doc["predicates"])
    assert set(rows) == {frozenset(), every} | {every - {p} for p in every}
    assert all(v["verdict"] == "valid" for v in rows.values()), rows
    assert foil_status(doc) == {
        str(ROVERS_PLAN): (
            "valid-in-concrete",
            "valid in the robot's own model: no explanation can refute it",
        )
    }
    assert doc["minimal_abstraction_set"] == []
    assert doc["note"]  # says why 𝕄_min is empty: no foil left to explain


@pytest.mark.parametrize("semantics", ["noop", "strict"])
def test_foil_without_calibration(rovers: tuple[Path, Path], nocal: Path, semantics: str) -> None:
    doc = run_json(*rovers, nocal, "--semantics", semantics, code=0)
    rows = table(doc, nocal)
    every = frozenset(p["name"] for p in doc["predicates"])
    assert rows[every]["verdict"] == "valid"
    concrete = rows[frozenset()]
    assert concrete["verdict"] == "invalid"
    # take_image is the first step of the foil, and needs the camera calibrated
    step = 1 + next(i for i, s in enumerate(plan_lines(nocal)) if s.startswith("(take_image"))
    reason = concrete["reason"]
    assert f"step {step} (take_image rover0 waypoint3 objective1 camera0 high_res)" in reason
    assert "(calibrated camera0 rover0)" in reason
    status, why = foil_status(doc)[str(nocal)]
    assert status == "considered"
    assert "(calibrated camera0 rover0)" in why
    assert [frozenset(m["unknown"]) for m in doc["minimal_abstraction_set"]] == [every]
    # knowing only `calibrated`: take_image certainly cannot apply. Under noop the foil stays
    # possible (the goal is not visible there); under strict its execution fails at take_image
    expected = "valid" if semantics == "noop" else "invalid"
    assert rows[every - {"calibrated"}]["verdict"] == expected

    text = run(*rovers, nocal, "--semantics", semantics)
    assert text.exit_code == 0, text.output
    robot_line = next(
        line for line in text.stdout.splitlines() if "fails in the robot's model" in line
    )
    assert "take_image" in robot_line and "(calibrated camera0 rover0)" in robot_line
    assert f"step {step}" in robot_line


def test_foil_without_calibration_refuted_when_calibrated_is_known(
    rovers: tuple[Path, Path], nocal: Path
) -> None:
    # ℙ without `calibrated`: take_image is certain in every node and never applies, so the goal
    # (communicated_image_data objective1 high_res) is missed in every node that sees it; nodes
    # dropping have_image or communicated_image_data still let the foil through (noop semantics)
    doc = run_json(*rovers, nocal, "--abstract", "have_image,communicated_image_data,at", code=0)
    rows = table(doc, nocal)
    assert len(rows) == 8
    for dropped, verdict in rows.items():
        expected = "valid" if dropped & {"have_image", "communicated_image_data"} else "invalid"
        assert verdict["verdict"] == expected, dropped
    assert [set(m["unknown"]) for m in doc["minimal_abstraction_set"]] == [
        {"have_image", "communicated_image_data", "at"}
    ]


# ℙ options -----------------------------------------------------------------------------------


def test_unknown_abstract_predicate_lists_the_domains_predicates(rovers: tuple[Path, Path]) -> None:
    result = run(*rovers, "--abstract", "calibrated,teleported")
    assert result.exit_code == 2
    assert "teleported" in result.stderr
    for name in rovers_names(*rovers):
        assert name in result.stderr
    assert "Traceback" not in result.output


def test_abstract_names_are_case_insensitive_and_deduplicated(rovers: tuple[Path, Path]) -> None:
    doc = run_json(*rovers, "--abstract", "Calibrated, have_image,calibrated", code=0)
    assert sorted(p["name"] for p in doc["predicates"]) == ["calibrated", "have_image"]
    assert doc["lattice"]["size"] == 4


def test_abstract_file_with_comments(rovers: tuple[Path, Path]) -> None:
    doc = run_json(*rovers, "--abstract-file", LATTICE / "rovers-predicates.txt", code=0)
    names = {p["name"] for p in doc["predicates"]}
    assert names == {"calibrated", "have_image", "have_soil_analysis"}
    assert doc["lattice"]["size"] == 8 and doc["lattice"]["listed"]
    assert {frozenset(n["unknown"]) for n in doc["nodes"]} == {
        frozenset(s)
        for s in [
            (),
            ("calibrated",),
            ("have_image",),
            ("have_soil_analysis",),
            ("calibrated", "have_image"),
            ("calibrated", "have_soil_analysis"),
            ("have_image", "have_soil_analysis"),
            ("calibrated", "have_image", "have_soil_analysis"),
        ]
    }
    roles = {p["name"]: p for p in doc["predicates"]}
    assert roles["calibrated"]["added_by"] == ["calibrate"]
    assert roles["calibrated"]["role"] == "fluent"


def test_abstract_file_unknown_name_points_at_file_line_column(
    rovers: tuple[Path, Path], tmp_path: Path
) -> None:
    path = tmp_path / "p.txt"
    path.write_text("# ℙ\ncalibrated\n\n  have_image   # ok\n   ; nothing\n  teleported ; no\n")
    result = run(*rovers, "--abstract-file", path)
    assert result.exit_code == 2
    assert f"{path}:6:3" in result.stderr  # line 6, column 3: where `teleported` starts
    assert "teleported" in result.stderr
    assert "calibrated" in result.stderr  # the hint lists the domain's predicates


def test_abstract_file_without_names_is_an_error(rovers: tuple[Path, Path], tmp_path: Path) -> None:
    path = tmp_path / "empty.txt"
    path.write_text("# nothing here\n\n")
    result = run(*rovers, "--abstract-file", path)
    assert result.exit_code == 2
    assert str(path) in result.stderr


def random_p(rovers: tuple[Path, Path], seed: int, fraction: str = "0.5") -> frozenset[str]:
    doc = run_json(*rovers, "--abstract-random", fraction, "--seed", str(seed), code=0)
    return frozenset(p["name"] for p in doc["predicates"])


def test_abstract_random_is_seeded(rovers: tuple[Path, Path]) -> None:
    names = set(rovers_names(*rovers))
    drawn = {seed: random_p(rovers, seed) for seed in range(5)}
    for seed, chosen in drawn.items():
        assert chosen <= names
        assert len(chosen) in (12, 13)  # half of 25
        assert random_p(rovers, seed) == chosen  # same seed, same ℙ
    assert len(set(drawn.values())) > 1  # different seeds differ for some seed
    assert random_p(rovers, 3, "1") == names
    assert len(random_p(rovers, 3, "0.04")) == 1  # 4% of 25 predicates: one


def test_abstract_random_is_seeded_across_processes(rovers: tuple[Path, Path]) -> None:
    """The same seed gives the same ℙ whatever the interpreter's string-hash seed."""
    chosen = set()
    for hash_seed in ("1", "2", "3"):
        doc = helm_process(
            "lattice", *rovers, "--abstract-random", "0.5", "--seed", "7", hash_seed=hash_seed
        )
        chosen.add(frozenset(p["name"] for p in doc["predicates"]))
    assert len(chosen) == 1


@pytest.mark.parametrize("fraction", ["0", "-0.5", "1.5", "nan"])
def test_abstract_random_out_of_range(rovers: tuple[Path, Path], fraction: str) -> None:
    result = run(*rovers, "--abstract-random", fraction)
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output


@pytest.mark.parametrize(
    "options",
    [
        ["--abstract", "calibrated", "--abstract-random", "0.5"],
        ["--abstract", "calibrated", "--abstract-file", str(LATTICE / "rovers-predicates.txt")],
        ["--abstract-file", str(LATTICE / "rovers-predicates.txt"), "--abstract-random", "0.5"],
        ["--abstract", "calibrated", "--lattice", str(LATTICE / "rovers-levels.toml")],
        ["--abstract-random", "0.5", "--lattice", str(LATTICE / "rovers-levels.toml")],
    ],
)
def test_combining_options_is_an_error(rovers: tuple[Path, Path], options: list[str]) -> None:
    result = run(*rovers, *options)
    assert result.exit_code == 2, result.output
    assert result.stderr.startswith("error:")


# custom lattices -----------------------------------------------------------------------------


def additivity_compiled() -> CompiledTask:
    return CompiledTask(load_task(ADDITIVITY / "domain.pddl", ADDITIVITY / "problem.pddl"))


def test_custom_lattice_levels_order_and_hasse_edges() -> None:
    compiled = additivity_compiled()
    lattice = read_lattice(LATTICE / "additivity-levels.toml", compiled.task.domain, compiled)
    assert not lattice.complete
    mask = compiled.predicate_mask
    by_name = {level.name: level.unknown for level in lattice.levels or ()}
    assert by_name == {
        "robot": 0,  # added: the robot's model is always the bottom
        "knows_p2": mask(["p1"]),
        "knows_p1": mask(["p2"]),
        "novice": mask(["p1", "p2"]),
    }
    assert lattice.top == lattice.predicates == mask(["p1", "p2"])
    assert lattice.size() == 4
    assert sorted(lattice.nodes()) == sorted(by_name.values())
    assert lattice.warnings == ()
    # the diamond: robot below both single levels, both below novice; no robot -> novice edge
    n = by_name
    assert sorted(lattice.hasse_edges()) == sorted(
        [
            (n["robot"], n["knows_p2"]),
            (n["robot"], n["knows_p1"]),
            (n["knows_p2"], n["novice"]),
            (n["knows_p1"], n["novice"]),
        ]
    )
    nodes = list(lattice.nodes())  # most concrete first: no node after a node it is below
    for i, low in enumerate(nodes):
        assert not any(high & low == high and high != low for high in nodes[i + 1 :])


def rovers_hasse(levels: dict[str, frozenset[str]]) -> set[tuple[str, str]]:
    """Hasse edges computed here: strict inclusion with no level strictly between."""
    edges = set()
    for low, lset in levels.items():
        for high, hset in levels.items():
            if lset < hset and not any(lset < m < hset for m in levels.values()):
                edges.add((low, high))
    return edges


ROVERS_LEVELS = {
    "robot": frozenset(),
    "camera": frozenset({"calibrated"}),
    "soil": frozenset({"have_soil_analysis"}),
    "image": frozenset({"have_image"}),
    "soil_novice": frozenset({"have_soil_analysis", "calibrated"}),
    "image_novice": frozenset({"have_image", "have_soil_analysis"}),
}


def test_custom_rovers_lattice_through_the_command(rovers: tuple[Path, Path]) -> None:
    doc = run_json(*rovers, "--lattice", LATTICE / "rovers-levels.toml", code=0)
    assert doc["lattice"] == {"kind": "custom", "size": 6, "listed": True, "warnings": []}
    assert {n["name"]: frozenset(n["unknown"]) for n in doc["nodes"]} == ROVERS_LEVELS
    assert {p["name"] for p in doc["predicates"]} == {
        "calibrated",
        "have_soil_analysis",
        "have_image",
    }
    compiled = CompiledTask(load_task(*rovers))
    lattice = read_lattice(LATTICE / "rovers-levels.toml", compiled.task.domain, compiled)
    names = {level.unknown: level.name for level in lattice.levels or ()}
    got = {(names[low], names[high]) for low, high in lattice.hasse_edges()}
    assert got == rovers_hasse(ROVERS_LEVELS)
    assert len(got) == 7


def test_non_proposition_conserving_lattice_warns(rovers: tuple[Path, Path]) -> None:
    doc = run_json(*rovers, "--lattice", LATTICE / "rovers-nonconserving.toml", code=0)
    warnings = doc["lattice"]["warnings"]
    assert warnings and all("proposition-conserving" in w for w in warnings)
    assert any("novice" in w for w in warnings)
    text = run(*rovers, "--lattice", LATTICE / "rovers-nonconserving.toml")
    assert text.exit_code == 0
    assert "warning:" in text.stdout and "proposition-conserving" in text.stdout


def lattice_error(rovers: tuple[Path, Path], tmp_path: Path, content: str) -> tuple[Path, str]:
    path = tmp_path / "levels.toml"
    path.write_text(content, encoding="utf-8")
    result = run(*rovers, "--lattice", path)
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    return path, result.stderr


def test_lattice_unknown_predicate_names_file_and_line(
    rovers: tuple[Path, Path], tmp_path: Path
) -> None:
    content = '[levels.a]\nunknown = ["calibrated"]\n\n[levels.b]\n'
    content += 'unknown = ["calibrated", "teleported"]\n'  # line 5
    path, err = lattice_error(rovers, tmp_path, content)
    assert "teleported" in err
    assert re.search(rf"{re.escape(str(path))}:5(:\d+)?:", err), err


def test_lattice_unknown_predicate_in_literal_string_names_the_line(
    rovers: tuple[Path, Path], tmp_path: Path
) -> None:
    content = "[levels.a]\nunknown = ['calibrated', 'teleported']\n"
    path, err = lattice_error(rovers, tmp_path, content)
    assert re.search(rf"{re.escape(str(path))}:2(:\d+)?:", err), err


def test_lattice_duplicate_level_reports_line_and_column(
    rovers: tuple[Path, Path], tmp_path: Path
) -> None:
    content = '[levels.a]\nunknown = ["calibrated"]\n\n[levels.a]\nunknown = ["have_image"]\n'
    path, err = lattice_error(rovers, tmp_path, content)
    # tomllib: "Cannot declare ('levels', 'a') twice (at line 4, column 10)"
    assert f"{path}:4:10" in err
    assert "twice" in err


@pytest.mark.parametrize(
    "content", ["", "# only a comment\n", "[levels]\n", 'title = "no levels"\n']
)
def test_lattice_without_levels_is_an_error(
    rovers: tuple[Path, Path], tmp_path: Path, content: str
) -> None:
    path, err = lattice_error(rovers, tmp_path, content)
    assert str(path) in err


def test_lattice_level_without_unknown_list_is_an_error(
    rovers: tuple[Path, Path], tmp_path: Path
) -> None:
    path, err = lattice_error(rovers, tmp_path, '[levels.a]\nunknown = "calibrated"\n')
    assert str(path) in err and "'a'" in err


def write_foils(tmp_path: Path) -> dict[str, Path]:
    robot = plan_lines(ROVERS_PLAN)
    foils = {
        "nocal": [s for s in robot if not s.startswith("(calibrate")],
        "nosoil": [s for s in robot if not s.startswith("(sample_soil")],
        "both": [s for s in robot if not s.startswith(("(sample_soil", "(calibrate"))],
    }
    return {name: write_plan(tmp_path / f"{name}.plan", steps) for name, steps in foils.items()}


@pytest.mark.parametrize("semantics", ["noop", "strict"])
@pytest.mark.parametrize("chosen", [("nocal",), ("nosoil",), ("nocal", "nosoil"), ("both",)])
def test_minimal_abstraction_set_on_custom_lattice_is_maximal_consistent_levels(
    rovers: tuple[Path, Path], tmp_path: Path, semantics: str, chosen: tuple[str, ...]
) -> None:
    foils = write_foils(tmp_path)
    paths = [foils[name] for name in chosen]
    levels_file = LATTICE / "rovers-levels.toml"
    doc = run_json(*rovers, *paths, "--lattice", levels_file, "--semantics", semantics)
    # brute force over the levels
    compiled = CompiledTask(load_task(*rovers))
    lattice = read_lattice(levels_file, compiled.task.domain, compiled)
    checker = AbstractChecker(compiled, Semantics(semantics), conflict_budget=0)
    plans = [compile_plan(compiled, read_plan(p)) for p in paths]
    verdicts = {
        level.name: [checker.check(plan, level.unknown).verdict for plan in plans]
        for level in lattice.levels or ()
    }
    assert all(Verdict.UNDECIDED not in v for v in verdicts.values())
    assert all(v is Verdict.INVALID for v in verdicts["robot"])  # every foil is a real foil
    considered = [
        i for i in range(len(plans)) if any(v[i] is Verdict.VALID for v in verdicts.values())
    ]
    consistent = {
        name for name, v in verdicts.items() if all(v[i] is Verdict.VALID for i in considered)
    }
    maximal = {
        name
        for name in consistent
        if not any(ROVERS_LEVELS[name] < ROVERS_LEVELS[other] for other in consistent)
    }
    if not considered:
        maximal = set()
    got = {m["name"] for m in doc["minimal_abstraction_set"]}
    assert got == maximal
    statuses = foil_status(doc)
    for i, path in enumerate(paths):
        expected = "considered" if i in considered else "valid-in-no-node"
        assert statuses[str(path)][0] == expected
    for row in doc["validity"]:
        name = row["node"]
        for i, path in enumerate(paths):
            assert row["foils"][str(path)]["verdict"] == verdicts[name][i].value
    if chosen == ("nocal", "nosoil") and semantics == "noop":
        # derived by hand: each novice level leaves both foils possible, no single level does
        assert got == {"soil_novice", "image_novice"}


def test_large_custom_lattice_table_shows_only_its_levels(
    rovers: tuple[Path, Path], nocal: Path, tmp_path: Path
) -> None:
    # 70 levels (plus the robot's): too many to list, so the table is a summary; the nodes of a
    # custom lattice are its levels (SEMANTICS.md §3), so every row must be one of them
    names = ["calibrated", "have_image", "have_soil_analysis", "have_rock_analysis"]
    names += ["full", "empty", "at"]
    combos = [c for r in (1, 2, 3, 4) for c in itertools.combinations(names, r)][:70]
    path = tmp_path / "many.toml"
    path.write_text(
        "".join(
            f"[levels.l{i}]\nunknown = [{', '.join(json.dumps(p) for p in c)}]\n"
            for i, c in enumerate(combos)
        )
    )
    doc = run_json(*rovers, nocal, "--lattice", path, code=0)
    assert doc["lattice"]["size"] == 71 and doc["lattice"]["listed"] is False
    levels: set[frozenset[str]] = {frozenset(c) for c in combos} | {frozenset()}
    assert {frozenset(m["unknown"]) for m in doc["minimal_abstraction_set"]} <= levels
    assert set(table(doc, nocal)) <= levels


def test_a_level_named_robot_does_not_shadow_the_robots_model(
    rovers: tuple[Path, Path], tmp_path: Path
) -> None:
    path = tmp_path / "robot.toml"
    path.write_text('[levels.robot]\nunknown = ["calibrated"]\n')
    result = run(*rovers, "--lattice", path, "--json")
    if result.exit_code == 2:  # refusing the reserved name is fine
        assert "robot" in result.stderr
        return
    doc = json.loads(result.stdout)
    names = [n["name"] for n in doc["nodes"]]
    assert len(names) == len(set(names)), doc["nodes"]  # two different models both "robot"


def planted_3sat(seed: int, n_vars: int, n_clauses: int) -> list[tuple[int, ...]]:
    """Random 3-clauses all satisfied by a hidden assignment: satisfiable by construction."""
    rng = random.Random(seed)
    planted = {v: rng.random() < 0.5 for v in range(1, n_vars + 1)}
    clauses: list[tuple[int, ...]] = []
    while len(clauses) < n_clauses:
        clause = tuple(rng.choice((v, -v)) for v in rng.sample(range(1, n_vars + 1), 3))
        if any(planted[abs(lit)] == (lit > 0) for lit in clause):
            clauses.append(clause)
    return clauses


def cnf_files(folder: Path, n_vars: int, clauses: list[tuple[int, ...]]) -> tuple[Path, Path]:
    """A problem for tests/data/lattice/cnf/domain.pddl and the plan that encodes the formula."""
    objects = [f"v{i}" for i in range(1, n_vars + 1)] + [f"k{j}" for j in range(len(clauses))]
    init = sorted(
        {f"({'pos' if x > 0 else 'neg'} v{abs(x)} k{j})" for j, c in enumerate(clauses) for x in c}
    )
    goal = " ".join(f"(c k{j})" for j in range(len(clauses)))
    problem = folder / "cnf.pddl"
    problem.write_text(
        f"(define (problem cnf-1) (:domain cnf) (:objects {' '.join(objects)})\n"
        f"  (:init {' '.join(init)})\n  (:goal (and {goal})))\n"
    )
    steps = [f"(choose v{v})" for v in range(1, n_vars + 1)]
    steps += [
        f"({'sat-pos' if x > 0 else 'sat-neg'} v{abs(x)} k{j})"
        for j, c in enumerate(clauses)
        for x in c
    ]
    return problem, write_plan(folder / "cnf.plan", steps)


@pytest.mark.parametrize(
    "budget",
    [
        "0",
        "1",
    ],
)
def test_undecided_level_is_not_silently_inconsistent(tmp_path: Path, budget: str) -> None:
    # Levels over the CNF domain: `goal_blind` does not know the clause atoms (the goal vanishes:
    # the foil is trivially valid); `chooser` does not know h, so the foil is valid there exactly
    # when the planted (satisfiable) formula is: both are consistent and incomparable. With a
    # conflict budget of 1 the SAT stage cannot decide `chooser`: 𝕄_min = {goal_blind} would be a
    # guess, which the contract forbids ("either exact or reported as undecided").
    clauses = planted_3sat(0, 60, 250)
    assert any(all(x > 0 for x in c) for c in clauses)  # so the robot's model refutes the foil
    problem, foil = cnf_files(tmp_path, 60, clauses)
    levels = tmp_path / "levels.toml"
    levels.write_text('[levels.goal_blind]\nunknown = ["c"]\n\n[levels.chooser]\nunknown = ["h"]\n')
    args: list[str | Path] = [LATTICE / "cnf" / "domain.pddl", problem, foil, "--lattice", levels]
    result = run(*args, "--conflict-budget", budget, "--json")
    doc = json.loads(result.stdout)
    verdicts = {row["node"]: row["foils"][str(foil)]["verdict"] for row in doc["validity"]}
    if budget == "0":
        assert result.exit_code == 0, result.output
        assert verdicts == {"robot": "invalid", "goal_blind": "valid", "chooser": "valid"}
        assert {m["name"] for m in doc["minimal_abstraction_set"]} == {"goal_blind", "chooser"}
        return
    assert verdicts["chooser"] == "undecided"  # the premise: the budget really runs out
    assert result.exit_code == 3, (result.exit_code, doc["minimal_abstraction_set"], doc["foils"])


@settings(max_examples=150, deadline=None)
@given(random_tasks(), st.lists(plans, min_size=1, max_size=3), st.data())
def test_minimal_abstraction_set_equals_brute_force_on_random_lattices(
    rt: RandomTask, foil_indices: list[list[int]], data: st.DataObject
) -> None:
    compiled = rt.compiled()
    foils = [Foil(f"f{i}", rt.plan(compiled, ix)) for i, ix in enumerate(foil_indices)]
    full = (1 << len(compiled.predicates)) - 1
    masks = data.draw(st.lists(st.integers(1, full), unique=True, max_size=6), label="levels")
    semantics = data.draw(st.sampled_from(Semantics), label="semantics")
    checker = AbstractChecker(compiled, semantics, conflict_budget=0)
    custom = Lattice(
        predicates=functools.reduce(operator.or_, masks, 0),
        levels=(Level("robot", 0), *(Level(f"l{i}", m) for i, m in enumerate(masks))),
    )
    complete = Lattice(full)
    for lattice, nodes in [(custom, [0, *masks]), (complete, list(range(full + 1)))]:
        valid = {
            (f.name, n): checker.check(f.actions, n).verdict is Verdict.VALID
            for f in foils
            for n in nodes
        }
        result = minimal_abstraction_set(lattice, checker, foils)
        status = {r.foil: r.status for r in result.foils}
        kept = []
        for f in foils:
            if valid[f.name, 0]:
                assert status[f.name] is FoilStatus.VALID_IN_CONCRETE
            elif not any(valid[f.name, n] for n in nodes):
                assert status[f.name] is FoilStatus.VALID_IN_NO_NODE
            else:
                assert status[f.name] is FoilStatus.CONSIDERED
                kept.append(f.name)
        consistent = [n for n in nodes if kept and all(valid[f, n] for f in kept)]
        maximal = {n for n in consistent if not any(n != m and n & m == n for m in consistent)}
        assert set(result.minimal) == maximal, (lattice.complete, masks)
        assert len(result.minimal) == len(set(result.minimal))
        if lattice.complete and consistent:
            assert maximal == {full}  # SEMANTICS.md §3: {ℙ} whenever any node is consistent


# foils excluded from the search ----------------------------------------------------------------


@pytest.mark.parametrize("semantics", ["noop", "strict"])
def test_foils_valid_in_concrete_or_in_no_node_are_reported_and_excluded(
    rovers: tuple[Path, Path], nocal: Path, tmp_path: Path, semantics: str
) -> None:
    # without communicate_image_data the goal (communicated_image_data objective1 high_res) is
    # visible and missed in every node over ℙ = {calibrated, have_image}
    nocomm = write_plan(
        tmp_path / "nocomm.plan",
        [s for s in plan_lines(ROVERS_PLAN) if not s.startswith("(communicate_image_data")],
    )
    doc = run_json(
        *rovers,
        ROVERS_PLAN,
        nocal,
        nocomm,
        "--abstract",
        "calibrated,have_image",
        "--semantics",
        semantics,
        code=0,
    )
    statuses = foil_status(doc)
    assert [f["foil"] for f in doc["foils"]] == [str(ROVERS_PLAN), str(nocal), str(nocomm)]
    assert statuses[str(ROVERS_PLAN)][0] == "valid-in-concrete"
    assert "robot" in statuses[str(ROVERS_PLAN)][1]
    assert statuses[str(nocal)][0] == "considered"
    status, reason = statuses[str(nocomm)]
    assert status == "valid-in-no-node"
    assert "(communicated_image_data objective1 high_res)" in reason
    # 𝕄_min is computed from nocal alone: had nocomm been kept, no node would be consistent
    assert [set(m["unknown"]) for m in doc["minimal_abstraction_set"]] == [
        {"calibrated", "have_image"}
    ]
    rows = table(doc, nocomm)
    assert all(v["verdict"] == "invalid" for v in rows.values())
    text = run(*rovers, ROVERS_PLAN, nocal, nocomm, "--abstract", "calibrated,have_image")
    assert text.exit_code == 0
    for path, status in [(ROVERS_PLAN, "valid-in-concrete"), (nocomm, "valid-in-no-node")]:
        line = next(x for x in text.stdout.splitlines() if x.strip().startswith(f"{path}:"))
        assert status in line


def test_only_excluded_foils_give_exit_1(rovers: tuple[Path, Path], tmp_path: Path) -> None:
    nocomm = write_plan(
        tmp_path / "nocomm.plan",
        [s for s in plan_lines(ROVERS_PLAN) if not s.startswith("(communicate_image_data")],
    )
    doc = run_json(*rovers, nocomm, "--abstract", "calibrated", code=1)
    assert doc["minimal_abstraction_set"] == []
    assert doc["note"]


def test_no_foils_lists_the_lattice_only() -> None:
    doc = run_json(ADDITIVITY / "domain.pddl", ADDITIVITY / "problem.pddl", code=0)
    assert doc["lattice"]["size"] == 8 and doc["lattice"]["listed"]
    assert len(doc["nodes"]) == 8
    assert "validity" not in doc and "minimal_abstraction_set" not in doc


# DOT output and listing ------------------------------------------------------------------------

_NODE = re.compile(r'^\s*(n\d+) \[label="([^"]*)"(.*)\];\s*$')
_EDGE = re.compile(r"^\s*(n\d+) -> (n\d+)")


def parse_dot(text: str) -> tuple[dict[str, tuple[str, bool]], list[tuple[str, str]]]:
    """Node id -> (label, filled) and the edges of helm-cli's DOT output."""
    assert text.lstrip().startswith("digraph")
    assert text.rstrip().endswith("}")
    nodes: dict[str, tuple[str, bool]] = {}
    edges = []
    for line in text.splitlines():
        if m := _NODE.match(line):
            nodes[m[1]] = (m[2], "fillcolor" in m[3])
        elif m := _EDGE.match(line):
            edges.append((m[1], m[2]))
    assert all(a in nodes and b in nodes for a, b in edges)
    return nodes, edges


def test_dot_of_complete_lattice_highlights_the_top(tmp_path: Path) -> None:
    dot = tmp_path / "lattice.dot"
    doc = run_json(
        ADDITIVITY / "domain.pddl",
        ADDITIVITY / "problem.pddl",
        ADDITIVITY / "foil.plan",
        "--abstract",
        "p1,p2",
        "--dot",
        dot,
        code=0,
    )
    nodes, edges = parse_dot(dot.read_text())
    assert len(nodes) == 4
    assert len(edges) == 4  # the diamond: each edge drops one predicate
    filled = [label for label, fill in nodes.values() if fill]
    assert len(filled) == 1 == len(doc["minimal_abstraction_set"])
    assert "top" in filled[0]


def test_dot_of_custom_lattice_highlights_each_maximal_level(
    rovers: tuple[Path, Path], tmp_path: Path
) -> None:
    foils = write_foils(tmp_path)
    dot = tmp_path / "levels.dot"
    result = run(
        *rovers,
        foils["nocal"],
        foils["nosoil"],
        "--lattice",
        LATTICE / "rovers-levels.toml",
        "--dot",
        dot,
    )
    assert result.exit_code == 0, result.output
    nodes, edges = parse_dot(dot.read_text())
    assert sorted(label for label, _ in nodes.values()) == sorted(ROVERS_LEVELS)
    assert sorted(label for label, fill in nodes.values() if fill) == [
        "image_novice",
        "soil_novice",
    ]
    labelled = {(nodes[a][0], nodes[b][0]) for a, b in edges}
    assert labelled == rovers_hasse(ROVERS_LEVELS)


def test_dot_of_large_lattice_is_written(
    rovers: tuple[Path, Path], nocal: Path, tmp_path: Path
) -> None:
    dot = tmp_path / "large.dot"
    result = run(*rovers, nocal, "--dot", dot)
    assert result.exit_code == 0, result.output
    nodes, _ = parse_dot(dot.read_text())
    assert 1 <= len(nodes) <= 1 + ROVERS_PREDICATES
    assert [label for label, fill in nodes.values() if fill] == ["top (knows none of ℙ)"]


SIX = "calibrated,have_image,have_soil_analysis,have_rock_analysis,full,empty"


def test_lattice_with_64_nodes_is_listed(rovers: tuple[Path, Path], nocal: Path) -> None:
    doc = run_json(*rovers, nocal, "--abstract", SIX, code=0)
    assert doc["lattice"]["size"] == 64
    assert doc["lattice"]["listed"] is True
    listed = {frozenset(n["unknown"]) for n in doc["nodes"]}
    assert len(listed) == len(doc["nodes"]) == 64
    assert set(table(doc, nocal)) == listed  # every node in the validity table


def test_lattice_with_128_nodes_is_summarised(rovers: tuple[Path, Path], nocal: Path) -> None:
    doc = run_json(*rovers, nocal, "--abstract", SIX + ",at", code=0)
    assert doc["lattice"]["size"] == 128
    assert doc["lattice"]["listed"] is False
    assert doc["nodes"] == []
    every = frozenset([*SIX.split(","), "at"])
    assert set(table(doc, nocal)) == {frozenset(), every} | {every - {p} for p in every}
    text = run(*rovers, nocal, "--abstract", SIX + ",at")
    assert "128 nodes" in text.stdout and "not listed" in text.stdout


# ℙ and node names follow the domain's declaration order -----------------------------------------


def test_predicates_keep_declaration_order_whatever_the_hash_seed() -> None:
    orders = set()
    for hash_seed in ("1", "2", "3", "4"):
        doc = helm_process(
            "lattice", ADDITIVITY / "domain.pddl", ADDITIVITY / "problem.pddl", hash_seed=hash_seed
        )
        orders.add(tuple(p["name"] for p in doc["predicates"]))
    assert orders == {("p1", "p2", "g")}  # (:predicates (p1) (p2) (g)), all on one line


@pytest.mark.parametrize("other", [(), ("--abstract", "calibrated")])
def test_seed_without_abstract_random_is_an_error(
    rovers: tuple[Path, Path], other: tuple[str, ...]
) -> None:
    # a seed that silently does nothing would make a user believe their run is the seeded one
    result = run(*rovers, *other, "--seed", "3")
    assert result.exit_code == 2
    assert "--seed only applies to --abstract-random" in result.stderr
    assert "Traceback" not in result.output
