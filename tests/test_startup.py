"""Start-up behaviour: what each command imports, the lazy command list, and the fast paths
(plain text without rich, plan lines memoised per task) giving exactly the output of the slow
ones. No timings here: those are benchmarks (benchmarks/bench_startup.py)."""

from __future__ import annotations

import importlib.metadata
import inspect
import io
import json
import os
import subprocess
import sys
from pathlib import Path

import click
import pytest
from click.testing import CliRunner
from conftest import DATA, PLANS, REPO, require_benchmarks
from rich.console import Console

from helm_cli import __version__
from helm_cli.abstraction.setup import LatticeChoice
from helm_cli.cli.common import PIPE_WIDTH
from helm_cli.cli.main import COMMANDS, LazyGroup, cli, load_command
from helm_cli.compiling.compiled import CompiledTask, compile_plan, compile_plan_text
from helm_cli.errors import HelmError
from helm_cli.explain.request import ExplainRequest, run_explain
from helm_cli.loading.load import load_task
from helm_cli.loading.plans import parse_plan_text
from helm_cli.render.explain import explain_plain, explain_text
from helm_cli.render.validation import validation_plain, validation_text
from helm_cli.semantics.validation import Semantics, validate

DOMAIN = REPO / "domains" / "rover-battery.pddl"
PROBLEM = REPO / "problems" / "rover-battery.pddl"
PLAN = REPO / "plans" / "rover-battery.plan"
FOIL = REPO / "foils" / "rover-battery-direct.plan"
LEVELS = REPO / "domains" / "rover-battery-levels.toml"
HEAVY = ("rich", "pysat", "unified_planning", "yaml", "helm_cli.search", "helm_cli.abstraction")
COMMAND_MODULES = tuple(entry.target.split(":")[0] for entry in COMMANDS.values())

_PROBE = """
import json, sys
from helm_cli.cli.main import main
sys.argv = ["helm-cli", *json.loads(sys.argv[1])]
try:
    main()
finally:
    sys.stdout.flush()
    print(json.dumps(sorted(sys.modules)), file=sys.stderr)
"""


def modules_after(args: list[str], cache: Path) -> tuple[int, str, set[str]]:
    """Run ``helm-cli ARGS`` in a fresh interpreter; its exit code, stdout and modules."""
    env = {**os.environ, "HELM_CLI_CACHE_DIR": str(cache)}
    env.pop("HELM_CLI_TASK_CACHE", None)
    result = subprocess.run(
        [sys.executable, "-c", _PROBE, json.dumps(args)],
        env=env,
        capture_output=True,
        text=True,
        cwd=REPO,
        check=False,
    )
    modules = set(json.loads(result.stderr.strip().splitlines()[-1]))
    return result.returncode, result.stdout, modules


def loaded(modules: set[str], prefixes: tuple[str, ...]) -> list[str]:
    return sorted(m for m in modules if any(m == p or m.startswith(p + ".") for p in prefixes))


@pytest.mark.parametrize("args", [["--version"], ["--help"], ["-h"]])
def test_version_and_help_import_no_command(tmp_path: Path, args: list[str]) -> None:
    code, out, modules = modules_after(args, tmp_path)
    assert code == 0 and out
    assert loaded(modules, HEAVY + COMMAND_MODULES + ("lark", "pddl", "importlib.metadata")) == []


def test_validate_imports_neither_rich_nor_search(tmp_path: Path) -> None:
    args = ["validate", str(DOMAIN), str(PROBLEM), str(PLAN), str(FOIL)]
    first = modules_after(args, tmp_path)  # loads the task, fills the caches
    second = modules_after(args, tmp_path)  # the task from the task cache
    for code, out, modules in (first, second):
        assert code == 1
        assert out.startswith(f"{PLAN}: valid under noop semantics")
        others = tuple(m for m in COMMAND_MODULES if m != "helm_cli.cli.validate")
        assert loaded(modules, HEAVY + others + ("helm_cli.semantics.incremental",)) == []
    assert {"pddl", "lark"} <= first[2]
    assert loaded(second[2], ("pddl", "lark")) == []  # a cached task needs no parser
    assert first[1] == second[1]


def test_plain_explain_does_not_import_rich(tmp_path: Path) -> None:
    args = ["explain", str(DOMAIN), str(PROBLEM), str(FOIL), "--lattice", str(LEVELS)]
    code, out, modules = modules_after(args, tmp_path)
    assert code == 0 and "explanation 1: reveal" in out
    unused = ("helm_cli.search.astar", "helm_cli.search.blind", "helm_cli.search.greedy")
    assert loaded(modules, ("rich", "unified_planning", "yaml", *unused)) == []
    assert "helm_cli.search.ihs" in modules


def test_registry_heuristic_names_are_astars() -> None:
    from helm_cli.search.astar import HEURISTICS
    from helm_cli.search.registry import HEURISTIC_NAMES

    assert tuple(HEURISTICS) == HEURISTIC_NAMES


def test_version_is_the_installed_distribution_version() -> None:
    result = CliRunner().invoke(cli, ["--version"])
    assert result.exit_code == 0
    assert result.output == f"helm-cli, version {__version__}\n"
    assert __version__ == importlib.metadata.version("helm-cli")


def test_every_command_module_is_in_the_registry() -> None:
    on_disk = {p.stem for p in (REPO / "helm_cli" / "cli").glob("*.py")} - {
        "__init__",
        "common",
        "main",
        "progress",  # shared helpers of the commands, not commands
    }
    assert {m.rsplit(".", 1)[1] for m in COMMAND_MODULES} == on_disk
    for name in COMMANDS:
        assert load_command(name).name == name


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_registry_help_is_the_commands_first_paragraph(name: str) -> None:
    command = load_command(name)
    assert command.help is not None
    first = inspect.cleandoc(command.help).split("\n\n")[0]
    assert " ".join(first.split()) == COMMANDS[name].help


def _commands_section(group: click.Group, width: int, eager: bool) -> str:
    ctx = click.Context(group, info_name="helm-cli", terminal_width=width)
    formatter = ctx.make_formatter()
    if eager:  # click's own listing, which imports every command to ask it for its help
        click.Group.format_commands(group, ctx, formatter)
    else:
        group.format_commands(ctx, formatter)
    return formatter.getvalue()


@pytest.mark.parametrize("width", [30, 50, 80, 100, 160])
def test_lazy_command_list_equals_clicks_listing(width: int) -> None:
    lazy = _commands_section(LazyGroup(name="helm-cli"), width, eager=False)
    eager = _commands_section(LazyGroup(name="helm-cli"), width, eager=True)
    assert lazy == eager
    for name in COMMANDS:
        assert f"  {name}" in lazy


def test_help_lists_every_command() -> None:
    result = CliRunner().invoke(cli, ["--help"], prog_name="helm-cli")
    assert result.exit_code == 0
    assert result.output.startswith("Usage: helm-cli [OPTIONS] COMMAND [ARGS]...")
    listed = result.output.split("Commands:\n", 1)[1].splitlines()
    assert [line.split()[0] for line in listed] == sorted(COMMANDS)


def test_an_unknown_command_is_a_usage_error() -> None:
    result = CliRunner().invoke(cli, ["valdate"])
    assert result.exit_code == 2
    # the project's error format (HelmGroup), listing the registry's commands without loading them
    error, hint = result.output.splitlines()
    assert error == "error: no such command 'valdate'"
    # the suggestion comes from every registered command, loaded or not
    assert hint == "  hint: did you mean validate? the commands are: " + ", ".join(sorted(COMMANDS))


# plain text equals rich's rendering to a pipe ---------------------------------------------


def rich_pipe(renderable: object, end: str = "\n") -> str:
    """What cli.common.stdout() prints off a terminal."""
    buffer = io.StringIO()
    console = Console(file=buffer, highlight=False, soft_wrap=True, force_terminal=False)
    console.width = PIPE_WIDTH
    console.print(renderable, end=end)
    return buffer.getvalue()


def _validations() -> list[tuple[str, Semantics, str]]:
    odd = "odd\tname\x07 with\rcontrol.plan"
    cases = [(PLAN.read_text(), s, str(PLAN)) for s in Semantics]
    cases += [(FOIL.read_text(), s, str(FOIL)) for s in Semantics]
    cases += [(PLAN.read_text() + "; cost = 7 (unit cost)\n", Semantics.NOOP, odd)]
    cases += [("", Semantics.NOOP, "empty.plan")]
    return cases


@pytest.mark.parametrize("index", range(len(_validations())))
def test_plain_validation_text_is_what_rich_prints(index: int) -> None:
    text, semantics, name = _validations()[index]
    compiled = CompiledTask(load_task(DOMAIN, PROBLEM))
    actions, declared = compile_plan_text(compiled, text, name)
    result = validate(compiled, actions, semantics, name, declared)
    assert validation_plain(result) == rich_pipe(validation_text(result), end="")


def _explain_requests() -> list[ExplainRequest]:
    base = {"domain": str(DOMAIN), "problem": str(PROBLEM), "foils": (str(FOIL),)}
    return [
        ExplainRequest(**base, plan=str(PLAN), lattice=LatticeChoice(lattice_file=str(LEVELS))),
        ExplainRequest(**base, k=3, method="astar"),
        ExplainRequest(**base, lattice=LatticeChoice(abstract="full_store")),  # nothing to do
        ExplainRequest(**{**base, "foils": (str(PLAN), str(FOIL))}, method="greedy"),
        ExplainRequest(**base, semantics="strict", cost_model="unit"),
    ]


@pytest.mark.parametrize("index", range(len(_explain_requests())))
def test_plain_explain_text_is_what_rich_prints(index: int) -> None:
    report = run_explain(_explain_requests()[index])
    assert explain_plain(report) == rich_pipe(explain_text(report))


def test_plain_and_rich_cli_output_agree(monkeypatch: pytest.MonkeyPatch) -> None:
    """The command's two paths: plain (a pipe) and rich (TTY_COMPATIBLE=0: rich, no colour)."""
    args = ["validate", str(DOMAIN), str(PROBLEM), str(PLAN), str(FOIL)]
    plain = CliRunner().invoke(cli, args)
    monkeypatch.setenv("TTY_COMPATIBLE", "0")
    rich = CliRunner().invoke(cli, args)
    assert plain.exit_code == rich.exit_code == 1
    assert plain.output == rich.output


# plan lines memoised per task -------------------------------------------------------------


def _reference(compiled: CompiledTask, text: str, file: str) -> object:
    try:
        plan = parse_plan_text(text, file)
        return compile_plan(compiled, plan), plan.declared_cost
    except HelmError as error:
        return type(error), error.message, str(error.location), error.hint


def _memoised(compiled: CompiledTask, text: str, file: str) -> object:
    try:
        return compile_plan_text(compiled, text, file)
    except HelmError as error:
        return type(error), error.message, str(error.location), error.hint


def _variants(text: str) -> list[str]:
    """The plan, its steps dropped, swapped and duplicated, broken lines in several places."""
    lines = text.splitlines()
    steps = [i for i, line in enumerate(lines) if line.strip().startswith("(")]
    out = [text, "\n".join(lines[:-1]), "\n".join(reversed(lines))]
    for i in steps[:6]:
        out.append("\n".join(lines[:i] + lines[i + 1 :]))  # dropped
        out.append("\n".join(lines[: i + 1] + lines[i:]))  # duplicated
        out.append("\n".join([*lines[:i], "(no-such-action a b)", *lines[i:]]))
        out.append("\n".join([*lines[:i], "not a step", *lines[i:]]))
        out.append("\n".join([*lines[:i], "()", *lines[i:], "; cost = 3 (unit cost)"]))
    if len(steps) > 2:  # a check error early and a format error late: the format error wins
        early, late = steps[0], steps[-1]
        broken = list(lines)
        broken[early] = lines[early].replace(")", " extra)")
        broken[late] = "broken line"
        out.append("\n".join(broken))
    return out


@pytest.mark.parametrize(
    ("domain", "problem", "plan"),
    [
        ("rovers", "p01", "p01"),
        ("barman", "pfile01-001", "pfile01-001"),
        ("woodworking", "p01", "p01"),
    ],
)
def test_memoised_plan_compilation_equals_parse_and_check(
    domain: str, problem: str, plan: str
) -> None:
    root = require_benchmarks()
    task = load_task(root / domain / "domain.pddl", root / domain / f"{problem}.pddl")
    text = (PLANS / domain / f"{plan}.plan").read_text()
    warm = CompiledTask(task)  # one task for every variant: lines seen before are memoised
    for variant in _variants(text):
        for _ in range(2):
            expected = _reference(CompiledTask(task), variant, "v.plan")
            assert _memoised(warm, variant, "v.plan") == _normalise(expected, warm, task)


def _normalise(expected: object, warm: CompiledTask, task: object) -> object:
    """Ground actions of another CompiledTask, compared by what they are, not by bit positions."""
    if isinstance(expected, tuple) and len(expected) == 2 and isinstance(expected[0], tuple):
        actions, declared = expected
        return tuple(warm.ground(a.name, a.args) for a in actions), declared
    return expected


def test_memoised_error_corpus_plans_give_the_same_errors() -> None:
    errors = DATA.parent / "errors"
    task = load_task(errors / "base-domain.pddl", errors / "base-problem.pddl")
    warm = CompiledTask(task)
    _memoised(warm, (errors / "base.plan").read_text(), "base.plan")
    plans = sorted(errors.glob("*.plan"))
    assert len(plans) > 5
    for path in plans:
        text = path.read_text()
        expected = _normalise(_reference(CompiledTask(task), text, path.name), warm, task)
        assert _memoised(warm, text, path.name) == expected
