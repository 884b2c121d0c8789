"""The README tells the truth: its examples print what it shows, the files they use are shipped,
and each command's synopsis names every option the command takes."""

from __future__ import annotations

import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

from helm_cli.cli.main import COMMANDS, load_command
from tests.conftest import benchmarks_root

REPO = Path(__file__).resolve().parent.parent
README = (REPO / "README.md").read_text(encoding="utf-8")
_BLOCK = re.compile(r"^```[a-z]*\n(.*?)^```", re.MULTILINE | re.DOTALL)
_SECONDS = re.compile(r"\b\d+\.\d+ s\b")
_SHIPPED = re.compile(r"(?<![\w$/.-])((?:domains|problems|foils|plans|tests)/[\w./*-]*[\w*])")
# paths the README shows inside a command's output folder (bench writes foils into --out)
_WRITTEN = {"foils/rovers/p01/foil-1.plan"}
P_OPTIONS = {"--abstract", "--abstract-file", "--abstract-random", "--seed"}


def examples() -> list[tuple[str, list[str]]]:
    """(command line, the output lines shown under it) for every ``$ helm-cli`` in the README."""
    found = []
    for block in _BLOCK.findall(README):
        lines = block.splitlines()
        i = 0
        while i < len(lines):
            if not lines[i].startswith("$ helm-cli"):
                i += 1
                continue
            command = lines[i][2:]
            while command.endswith("\\"):
                i += 1
                command = command[:-1] + " " + lines[i].strip()
            i += 1
            shown = []
            while i < len(lines) and not lines[i].startswith("$ "):
                shown.append(lines[i])
                i += 1
            while shown and (not shown[-1].strip() or shown[-1].startswith("# ")):
                shown.pop()  # a comment that introduces the next command, not output
            found.append((command, shown))
    return found


EXAMPLES = examples()


def test_the_readme_has_examples() -> None:
    assert len(EXAMPLES) >= 7


@pytest.mark.parametrize("path", sorted(set(_SHIPPED.findall(README)) - _WRITTEN))
def test_files_the_readme_uses_are_shipped(path: str) -> None:
    assert list(REPO.glob(path)), path  # a pattern such as foils/grocery-*.plan: some file


@pytest.mark.parametrize(("command", "shown"), EXAMPLES, ids=[c[:60] for c, _ in EXAMPLES])
def test_examples_print_what_the_readme_shows(
    command: str, shown: list[str], tmp_path: Path
) -> None:
    if "$HELM_BENCHMARKS" in command:
        root = benchmarks_root()
        if not (root / "rovers" / "domain.pddl").is_file():
            pytest.skip(f"IPC benchmarks not found at {root}")
        command = command.replace("$HELM_BENCHMARKS", str(root))
    out_folder = str(tmp_path / "out")
    Path(out_folder).mkdir()  # as in a clone, where `out/` is the examples' (git-ignored) folder
    args = []
    for word in shlex.split(command.replace("out/", out_folder + "/"))[1:]:
        # the shell would expand a pattern such as foils/grocery-*.plan
        args += sorted(str(p.relative_to(REPO)) for p in REPO.glob(word)) if "*" in word else [word]
    result = subprocess.run(
        [sys.executable, "-m", "helm_cli", *args],
        capture_output=True,
        text=True,
        cwd=REPO,
        timeout=300,
        check=False,
        env={**os.environ, "COLUMNS": "160"},
    )
    printed = [
        _SECONDS.sub("T s", line.rstrip()) for line in (result.stdout + result.stderr).splitlines()
    ]
    position = 0
    for line in shown:
        wanted = _SECONDS.sub("T s", line.replace("out/", out_folder + "/").rstrip())
        if not wanted or wanted.strip() == "...":
            continue
        assert wanted in printed[position:], (wanted, "\n".join(printed))
        position = printed.index(wanted, position) + 1


def _section(name: str) -> str:
    match = re.search(rf"^### `helm-cli {name}\b(.*?)`$", README, re.MULTILINE)
    assert match, f"the README has no section for '{name}'"
    return match.group(1)


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_synopsis_names_every_option(name: str) -> None:
    synopsis = _section(name)
    command = load_command(name)
    for param in command.params:
        if not param.opts or not param.opts[0].startswith("-") or param.name == "help":
            continue
        named = any(re.search(rf"(?<![\w-]){re.escape(o)}\b", synopsis) for o in param.opts)
        if set(param.opts) & P_OPTIONS and not named:
            assert "ℙ options" in synopsis, name
            continue
        assert named, (name, param.opts)
