"""`helm-cli demo [rover|grocery] [--json]`"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import click

from helm_cli.cli.common import ExitCode, emit_json, handle_errors, json_option
from helm_cli.demo.examples import examples_root
from helm_cli.demo.run import StepRun, command_line, run_step, step_argv
from helm_cli.demo.scenarios import SCENARIOS


@click.command("demo")
@click.argument("scenario", required=False, type=click.Choice(list(SCENARIOS)))
@json_option
@handle_errors
def demo_command(scenario: str | None, as_json: bool) -> int:
    """Run the shipped examples: each command as you can copy it, then its output.

    SCENARIO is one example (default: all of them). Exit 0 when every step ends as the example
    documents, 4 when one does not (a bug).
    """
    group = click.get_current_context().find_root().command
    root, cwd = examples_root(), Path.cwd()
    chosen = [SCENARIOS[scenario]] if scenario else list(SCENARIOS.values())
    documents: list[dict[str, Any]] = []
    failed: list[StepRun] = []
    for number, current in enumerate(chosen):
        if not as_json:
            click.echo(("\n" if number else "") + f"== {current.name}: {current.title}")
        runs = []
        for step in current.steps:
            argv = step_argv(step, root, cwd) + (("--json",) if as_json else ())
            if not as_json:
                click.echo(f"\n# {step.say}")
                click.echo(f"$ {command_line(argv)}")
            done = run_step(group, step, argv, capture=as_json)
            runs.append(done)
            if not done.as_expected:
                failed.append(done)
        documents.append(
            {
                "name": current.name,
                "title": current.title,
                "steps": [_step_json(done) for done in runs],
            }
        )
    if as_json:
        emit_json(
            {
                "schema": "helm-cli/demo/1",
                "examples": str(root),
                "ok": not failed,
                "scenarios": documents,
            }
        )
    for done in failed:
        click.echo(
            f"internal error: the shipped example step `{done.command}` exited {done.exit_code}, "
            f"expected {done.step.expect}; please report it",
            err=True,
        )
    return ExitCode.INTERNAL if failed else ExitCode.OK


def _step_json(done: StepRun) -> dict[str, Any]:
    return {
        "say": done.step.say,
        "command": done.command,
        "argv": list(done.argv),
        "exit_code": done.exit_code,
        "expected_exit_code": done.step.expect,
        "output": json.loads(done.output) if done.output else None,
    }
