"""`helm-cli demo`: the shipped scenarios, the commands it prints, and the installed wheel.

The demo prints each step as a command a user can copy, then its output. The tests take that
literally: every printed command is split as a shell would and run again, from the same folder,
and must print what the demo showed under it. The wheel test builds helm-cli's wheel, installs it
into a fresh virtual environment outside the repository and runs `helm-cli demo grocery` there,
so the example files must really ship as package data.
"""

from __future__ import annotations

import json
import os
import re
import shlex
import subprocess
import sys
import sysconfig
import zipfile
from collections.abc import Iterator
from importlib.util import find_spec
from pathlib import Path
from typing import Any

import pytest
from click.testing import CliRunner, Result

from helm_cli.cli.main import cli
from helm_cli.demo import scenarios
from helm_cli.demo.examples import EXAMPLE_FOLDERS, examples_root
from helm_cli.demo.scenarios import SCENARIOS, Example, Scenario, Step

REPO = Path(__file__).resolve().parent.parent
SECONDS = re.compile(r"; \d+(\.\d+)? s$", re.MULTILINE)  # explain's measured time


def demo(*args: str) -> Result:
    return CliRunner().invoke(cli, ["demo", *args])


def shown_steps(out: str) -> Iterator[tuple[str, str]]:
    """(command line, the output shown under it) for every `$ ` line of the demo's text."""
    lines = out.splitlines()
    starts = [i for i, line in enumerate(lines) if line.startswith("$ ")]
    for start in starts:
        end = start + 1
        while end < len(lines) and not lines[end].startswith(("# ", "== ", "$ ")):
            end += 1
        yield lines[start][2:], "\n".join(lines[start + 1 : end]).rstrip("\n")


def test_examples_are_the_repository_folders_in_a_development_install() -> None:
    assert examples_root() == REPO


def test_every_step_names_existing_example_files() -> None:
    for scenario in SCENARIOS.values():
        for step in scenario.steps:
            for arg in step.args:
                if isinstance(arg, Example):
                    assert arg.path.split("/")[0] in EXAMPLE_FOLDERS
                    assert (REPO / arg.path).is_file(), arg.path


@pytest.mark.parametrize("name", [*SCENARIOS, None])
def test_printed_commands_reproduce_the_printed_output(
    name: str | None, monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    monkeypatch.chdir(REPO)
    result = demo(*([name] if name else []))
    assert result.exit_code == 0, result.output
    chosen = [SCENARIOS[name]] if name else list(SCENARIOS.values())
    for scenario in chosen:
        assert f"== {scenario.name}: {scenario.title}\n" in result.stdout
    steps = list(shown_steps(result.stdout))
    assert len(steps) == sum(len(s.steps) for s in chosen)
    for (line, shown), step in zip(steps, [s for c in chosen for s in c.steps], strict=True):
        argv = shlex.split(line)
        assert argv[0] == "helm-cli"
        for arg in argv[1:]:
            if arg.endswith((".pddl", ".plan", ".toml")):
                assert not Path(arg).is_absolute() and (REPO / arg).is_file()  # relative to here
        again = CliRunner().invoke(cli, argv[1:])
        assert again.exit_code == step.expect
        assert SECONDS.sub("", again.stdout.rstrip("\n")) == SECONDS.sub("", shown)


def test_grocery_shows_a_different_explanation_to_each_level() -> None:
    result = demo("grocery")
    assert result.exit_code == 0, result.output
    out = result.stdout
    for level, predicate, cost in [
        ("naive", "is_putdown_pose", 3),
        ("operator", "is_pickup_pose", 1),
        ("designer", "is_collision_free_traj", 4),
    ]:
        command, shown = next((c, s) for c, s in shown_steps(out) if c.endswith(f"--user {level}"))
        assert f"explanation 1: reveal {predicate} (cost {cost}, size 1)" in shown, command
        assert f"the user's model (--user): {level} (does not know " in shown
    last_command, last = list(shown_steps(out))[-1]
    assert "--user" not in last_command
    assert "minimal abstraction set: naive (does not know " in last


def test_from_another_folder_paths_are_absolute(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    monkeypatch.chdir(tmp_path)
    result = demo("rover")
    assert result.exit_code == 0, result.output
    for line, _ in shown_steps(result.stdout):
        files = [a for a in shlex.split(line) if a.endswith((".pddl", ".plan", ".toml"))]
        assert files and all(Path(f).is_absolute() and Path(f).is_file() for f in files)


def test_json_is_one_document_with_every_step(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(REPO)
    result = demo("--json")
    assert result.exit_code == 0, result.output
    doc: dict[str, Any] = json.loads(result.stdout)
    assert doc["schema"] == "helm-cli/demo/1"
    assert doc["ok"] is True
    assert doc["examples"] == str(REPO)
    assert [s["name"] for s in doc["scenarios"]] == list(SCENARIOS)
    for scenario, expected in zip(doc["scenarios"], SCENARIOS.values(), strict=True):
        assert [s["say"] for s in scenario["steps"]] == [s.say for s in expected.steps]
        for step in scenario["steps"]:
            assert step["exit_code"] == step["expected_exit_code"]
            assert shlex.split(step["command"]) == ["helm-cli", *step["argv"]]
            assert step["output"]["schema"] == f"helm-cli/{step['argv'][0]}/1"
            # the same document as the command itself prints with --json
            assert step["argv"][-1] == "--json"
            again = CliRunner().invoke(cli, step["argv"])
            assert again.exit_code == step["exit_code"]
            assert {**json.loads(again.stdout), "seconds": 0} == {**step["output"], "seconds": 0}
    grocery = doc["scenarios"][1]["steps"]
    naive = next(s for s in grocery if s["argv"][-3:-1] == ["--user", "naive"])
    assert [e["predicates"] for e in naive["output"]["explanations"]] == [["is_putdown_pose"]]


def test_a_step_that_misbehaves_is_an_internal_error(monkeypatch: pytest.MonkeyPatch) -> None:
    wrong = Scenario(
        "wrong",
        "validate expected to succeed on an invalid foil",
        (
            Step(
                "x",
                (
                    "validate",
                    Example("domains/grocery.pddl"),
                    Example("problems/grocery.pddl"),
                    Example("foils/grocery-low-grasp.plan"),
                ),
                0,
            ),
        ),
    )
    monkeypatch.setitem(scenarios.SCENARIOS, "rover", wrong)
    result = demo("rover")
    assert result.exit_code == 4
    assert "internal error: the shipped example step `helm-cli validate " in result.stderr
    assert "exited 1, expected 0" in result.stderr
    doc = json.loads(demo("rover", "--json").stdout)
    assert doc["ok"] is False


def test_unknown_scenario_exits_2() -> None:
    result = demo("kitchen")
    assert result.exit_code == 2
    assert "kitchen" in result.stderr


def test_make_demo_runs_the_demo() -> None:
    recipe = (REPO / "Makefile").read_text().split("\ndemo:", 1)[1].split("\n\n", 1)[0]
    assert "helm-cli demo\n" in recipe + "\n"


# the installed wheel ----------------------------------------------------------------------------


def build_wheel(out: Path) -> Path:
    """`pip wheel` of the repository; without build isolation when hatchling is here (offline)."""
    isolation = [] if find_spec("hatchling") is None else ["--no-build-isolation"]
    subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "wheel",
            "--no-deps",
            *isolation,
            "-q",
            "-w",
            str(out),
            str(REPO),
        ],
        check=True,
        capture_output=True,
    )
    [wheel] = out.glob("helm_cli-*.whl")
    return wheel


def test_demo_runs_from_a_wheel_in_a_fresh_venv(tmp_path: Path) -> None:
    wheel = build_wheel(tmp_path / "dist")
    with zipfile.ZipFile(wheel) as archive:
        shipped = {n for n in archive.namelist() if n.startswith("helm_cli/examples/")}
        for folder in EXAMPLE_FOLDERS:  # every example file, byte for byte, and nothing else
            for path in (REPO / folder).iterdir():
                name = f"helm_cli/examples/{folder}/{path.name}"
                assert archive.read(name) == path.read_bytes(), name
        assert len(shipped) == sum(len(list((REPO / f).iterdir())) for f in EXAMPLE_FOLDERS)
        assert not any(n.startswith(("tests/", "domains/")) for n in archive.namelist())
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True)
    python = venv / "bin" / "python"
    subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "--python",
            str(python),
            "install",
            "-q",
            "--no-deps",
            "--no-index",
            str(wheel),
        ],
        check=True,
        capture_output=True,
    )
    # helm-cli's dependencies come from this environment; its own .pth files (the editable
    # install's path to the repository) are not processed from a path listed in a .pth file
    site = Path(
        subprocess.run(
            [str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
            check=True,
            capture_output=True,
            text=True,
        ).stdout.strip()
    )
    (site / "helm_deps.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    env = {k: v for k, v in os.environ.items() if not k.startswith("PYTHON")}
    work = tmp_path / "work"  # a folder of the user's, outside the venv and the repository
    work.mkdir()
    where = subprocess.run(
        [str(python), "-c", "import helm_cli; print(helm_cli.__file__)"],
        cwd=work,
        env=env,
        check=True,
        capture_output=True,
        text=True,
    )
    assert Path(where.stdout.strip()).is_relative_to(site)  # not the repository
    run = subprocess.run(
        [str(venv / "bin" / "helm-cli"), "demo", "grocery"],
        cwd=work,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 0, run.stderr
    assert run.stderr == ""
    examples = site / "helm_cli" / "examples"
    assert f"$ helm-cli explain {examples / 'domains' / 'grocery.pddl'} " in run.stdout
    assert "explanation 1: reveal is_putdown_pose (cost 3, size 1)" in run.stdout
    assert "explanation 1: reveal is_collision_free_traj (cost 4, size 1)" in run.stdout
    assert str(REPO) not in run.stdout
