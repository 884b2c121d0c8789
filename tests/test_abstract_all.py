"""`helm-cli abstract --all`: a whole lattice of abstract models, one folder per node.

Every written file must parse again with the `pddl` library, under both semantics; the strict
files with unified-planning too. The folders are what the lattice says (checked against the TOML
file and against binomial counts computed here), and each written model, re-loaded, decides the
shipped foils as the original task does at that node: a round trip through the files.
"""

from __future__ import annotations

import json
import tomllib
from math import comb
from pathlib import Path
from typing import Any

import pddl
import pytest
from click.testing import CliRunner, Result
from pddl.requirements import Requirements
from unified_planning.io import PDDLReader
from unified_planning.shortcuts import get_environment

from helm_cli.abstraction.export import MAX_WRITTEN_NODES
from helm_cli.cli.main import cli
from helm_cli.compiling.compiled import CompiledTask, compile_plan
from helm_cli.loading.load import load_task
from helm_cli.loading.plans import read_plan
from helm_cli.semantics.abstract import AbstractChecker
from helm_cli.semantics.validation import Semantics

get_environment().credits_stream = None

REPO = Path(__file__).resolve().parent.parent
GROCERY = (REPO / "domains" / "grocery.pddl", REPO / "problems" / "grocery.pddl")
GROCERY_LEVELS = REPO / "domains" / "grocery-levels.toml"
ROVER = (REPO / "domains" / "rover-battery.pddl", REPO / "problems" / "rover-battery.pddl")
ROVER_LEVELS = REPO / "domains" / "rover-battery-levels.toml"
FOILS = [*sorted((REPO / "foils").glob("grocery-*.plan")), REPO / "plans" / "grocery.plan"]


def run(*args: str | Path) -> Result:
    return CliRunner().invoke(cli, ["abstract", *map(str, args)])


def run_json(*args: str | Path) -> dict[str, Any]:
    result = run(*args, "--json")
    assert result.exit_code == 0, result.output
    document: dict[str, Any] = json.loads(result.stdout)
    assert document["schema"] == "helm-cli/abstract-all/1"
    return document


def parses(
    folder: Path, unknown: list[str], all_predicates: set[str], semantics: str, up: bool = True
) -> None:
    domain = pddl.parse_domain(folder / "domain.pddl")
    problem = pddl.parse_problem(folder / "problem.pddl")
    assert str(problem.domain_name) == str(domain.name)
    assert {str(p.name) for p in domain.predicates} == all_predicates - set(unknown)
    fond = "(oneof" in (folder / "domain.pddl").read_text()
    assert (Requirements.NON_DETERMINISTIC in domain.requirements) == fond
    if semantics == "strict":
        assert not fond
    if semantics == "strict" and up:
        PDDLReader().parse_problem(str(folder / "domain.pddl"), str(folder / "problem.pddl"))


@pytest.mark.parametrize("semantics", ["noop", "strict"])
@pytest.mark.parametrize(
    ("task", "levels"), [(GROCERY, GROCERY_LEVELS), (ROVER, ROVER_LEVELS)], ids=["grocery", "rover"]
)
def test_all_levels_of_a_lattice_file(
    tmp_path: Path, task: tuple[Path, Path], levels: Path, semantics: str
) -> None:
    doc = run_json(*task, "--all", "--lattice", levels, "--out", tmp_path, "--semantics", semantics)
    declared = {
        name: set(body["unknown"])
        for name, body in tomllib.loads(levels.read_text())["levels"].items()
    }
    if not any(not unknown for unknown in declared.values()):
        declared["robot"] = set()  # the robot's own model is always a node
    written = {node["name"]: set(node["unknown"]) for node in doc["nodes"]}
    assert written == declared
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(declared)
    all_predicates = {str(p.name) for p in pddl.parse_domain(task[0]).predicates}
    for node in doc["nodes"]:
        folder = tmp_path / node["name"]
        assert node["domain"] == str(folder / "domain.pddl")
        parses(folder, node["unknown"], all_predicates, semantics)


@pytest.mark.parametrize("semantics", list(Semantics), ids=lambda s: s.value)
def test_written_levels_decide_the_foils_as_the_original_task(
    tmp_path: Path, semantics: Semantics
) -> None:
    doc = run_json(
        *GROCERY,
        "--all",
        "--lattice",
        GROCERY_LEVELS,
        "--out",
        tmp_path,
        "--semantics",
        semantics.value,
    )
    original = CompiledTask(load_task(*GROCERY))
    checker = AbstractChecker(original, semantics)
    for node in doc["nodes"]:
        written = CompiledTask(
            load_task(node["domain"], node["problem"], allow_nondeterministic=True)
        )
        written_checker = AbstractChecker(written, semantics)
        lam = original.predicate_mask(node["unknown"])
        for foil in FOILS:
            plan = read_plan(foil)
            expected = checker.check(compile_plan(original, plan), lam).verdict
            got = written_checker.check(compile_plan(written, plan), 0).verdict
            assert got == expected, (node["name"], foil.name)


@pytest.mark.parametrize("semantics", ["noop", "strict"])
@pytest.mark.parametrize("depth", [1, 2, 3])
def test_top_levels_of_the_complete_lattice(tmp_path: Path, depth: int, semantics: str) -> None:
    chosen = ["in", "holding", "handempty", "is_pickup_pose", "is_putdown_pose"]
    doc = run_json(
        *GROCERY,
        "--all",
        "--depth",
        str(depth),
        "--abstract",
        ",".join(chosen),
        "--out",
        tmp_path,
        "--semantics",
        semantics,
    )
    nodes = doc["nodes"]
    assert len(nodes) == sum(comb(len(chosen), k) for k in range(depth))
    assert nodes[0] == {**nodes[0], "name": "top", "unknown": chosen}
    # level k: exactly the nodes with k predicates of ℙ revealed, each once
    revealed = [frozenset(chosen) - set(n["unknown"]) for n in nodes]
    assert len(set(revealed)) == len(revealed)
    assert sorted(len(r) for r in revealed) == [len(r) for r in revealed]
    assert max(len(r) for r in revealed) == depth - 1
    for node, shown in zip(nodes[1:], revealed[1:], strict=True):
        assert node["name"] == "top-minus-" + "+".join(p for p in chosen if p in shown)
    all_predicates = {str(p.name) for p in pddl.parse_domain(GROCERY[0]).predicates}
    for number, node in enumerate(nodes):
        # unified-planning's reader is slow: the top and one node per level are enough for it
        up = number == 0 or node["name"].count("+") != nodes[number - 1]["name"].count("+")
        parses(tmp_path / node["name"], node["unknown"], all_predicates, semantics, up)


def test_the_whole_small_lattice_ends_with_the_robot(tmp_path: Path) -> None:
    doc = run_json(*GROCERY, "--all", "--abstract", "is_pickup_pose,in", "--out", tmp_path)
    assert [n["name"] for n in doc["nodes"]] == [
        "top",
        "top-minus-in",
        "top-minus-is_pickup_pose",
        "robot",
    ]
    assert doc["nodes"][-1]["unknown"] == []


def test_text_output_lists_the_folders(tmp_path: Path) -> None:
    result = run(*GROCERY, "--all", "--lattice", GROCERY_LEVELS, "--out", tmp_path)
    assert result.exit_code == 0, result.output
    assert f"wrote 4 nodes under {tmp_path}/" in result.stdout
    assert "  naive/: unknown is_pickup_pose, is_putdown_pose, is_collision_free_traj\n" in (
        result.stdout
    )
    assert "  robot/: unknown none\n" in result.stdout


@pytest.mark.parametrize(
    ("options", "count"),
    [
        ([], 2**13),  # the grocery domain has 13 predicates
        (["--depth", "4"], 1 + 13 + comb(13, 2) + comb(13, 3)),
    ],
)
def test_too_many_nodes_are_refused_with_the_count(
    tmp_path: Path, options: list[str], count: int
) -> None:
    assert count > MAX_WRITTEN_NODES
    result = run(*GROCERY, "--all", *options, "--out", tmp_path / "out")
    assert result.exit_code == 2, result.output
    first, hint = result.stderr.splitlines()
    assert first.startswith(f"error: --all would write {count} nodes")
    assert f"at most {MAX_WRITTEN_NODES}" in first
    assert hint.startswith("  hint: lower --depth")
    assert not (tmp_path / "out").exists()


def test_the_largest_allowed_depth_is_written(tmp_path: Path) -> None:
    # 1 + 13 + 78 = 92 nodes: under the limit
    doc = run_json(*GROCERY, "--all", "--depth", "3", "--out", tmp_path)
    assert len(doc["nodes"]) == 92


@pytest.mark.parametrize(
    ("options", "needle"),
    [
        (["--depth", "2"], "--depth goes with --all"),
        (["--node", "in", "--abstract", "in"], "go with --all"),
        (["--all", "--node", "in"], "exactly one of --node, --level and --all"),
        (["--all", "--depth", "2", "--lattice", str(GROCERY_LEVELS)], "complete lattice"),
        (["--all", "--lattice", str(GROCERY_LEVELS), "--abstract", "in"], "--lattice defines ℙ"),
        (["--all", "--depth", "0"], "0"),
    ],
)
def test_bad_options_exit_2(tmp_path: Path, options: list[str], needle: str) -> None:
    result = run(*GROCERY, *options, "--out", tmp_path / "out")
    assert result.exit_code == 2, result.output
    assert needle in result.stderr
    assert not (tmp_path / "out").exists()


def test_a_level_name_that_is_no_folder_name_exits_2(tmp_path: Path) -> None:
    lattice = tmp_path / "levels.toml"
    lattice.write_text('[levels."../escape"]\nunknown = ["in"]\n')
    result = run(*GROCERY, "--all", "--lattice", lattice, "--out", tmp_path / "out")
    assert result.exit_code == 2, result.output
    assert "cannot be a folder name" in result.stderr
    assert not (tmp_path / "escape").exists() and not (tmp_path / "out").exists()
