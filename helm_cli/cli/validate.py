"""`helm-cli validate DOMAIN PROBLEM PLAN...`"""

from __future__ import annotations

import sys

import click

from helm_cli.cli.common import (
    ExitCode,
    emit_json,
    handle_errors,
    input_file,
    json_option,
    plain_stdout,
    semantics_option,
    stdout,
)
from helm_cli.cli.progress import ProgressLine
from helm_cli.compiling.compiled import CompiledTask, compile_plan_file
from helm_cli.loading.load import load_task
from helm_cli.render.validation import validation_plain, validation_text, validations_json
from helm_cli.semantics.validation import Semantics, validate


@click.command("validate")
@click.argument("domain", type=input_file)
@click.argument("problem", type=input_file)
@click.argument("plans", nargs=-1, required=True, type=input_file)
@semantics_option
@json_option
@handle_errors
def validate_command(
    domain: str, problem: str, plans: tuple[str, ...], semantics: str, as_json: bool
) -> int:
    """Validate plans: exit 0 when all are valid, 1 when some are not, 2 on bad input."""
    mode = Semantics(semantics)
    results = []
    with ProgressLine() as progress:
        progress.phase(f"loading {domain} and {problem}")
        compiled = CompiledTask(load_task(domain, problem))
        for index, path in enumerate(plans, start=1):
            progress.phase(f"validating {path} ({index} of {len(plans)})")
            actions, declared_cost = compile_plan_file(compiled, path)
            results.append(validate(compiled, actions, mode, path, declared_cost))
    if as_json:
        emit_json(validations_json(results))
    elif plain_stdout():  # the common case in scripts and CI: no rich import, no rendering
        sys.stdout.write("".join(validation_plain(r) for r in results))
    else:
        console = stdout()
        for result in results:
            console.print(validation_text(result), end="")
    return ExitCode.OK if all(r.valid for r in results) else ExitCode.NEGATIVE
