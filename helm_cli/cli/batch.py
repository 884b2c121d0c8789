"""`helm-cli batch MANIFEST.jsonl`: one explain request per line, one JSON result per line.

The lines run as tasks on an executor (this process, ``--jobs`` local processes, or a Dask
cluster with ``--scheduler``); results are written in input order as soon as each one and all
before it are done, so an interrupt loses nothing that finished.
"""

from __future__ import annotations

import json
import os
import signal
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import asdict
from pathlib import Path
from types import FrameType
from typing import Any, TextIO

import click
from rich.progress import Progress

from helm_cli.cli.common import (
    ExitCode,
    check_executor_options,
    executor_options,
    handle_errors,
    input_file,
    stderr,
)
from helm_cli.cli.explain import exit_code
from helm_cli.errors import HelmError, OptionError
from helm_cli.executors import (
    DEFAULT_RETRIES,
    ExecutorSpec,
    Outcome,
    OutcomeStatus,
    Reorder,
    open_executor,
)
from helm_cli.explain.manifest import LineError, ManifestLine, read_manifest, request_files
from helm_cli.explain.request import ExplainRequest, run_explain
from helm_cli.loading.load import read_text
from helm_cli.outputs import check_writable
from helm_cli.regression.expected import compare, expected_text, parse_expected
from helm_cli.render.explain import explain_json
from helm_cli.render.regression import comparison_text

Result = dict[str, Any]

# a task that produced no result: its line's exit code, and what the user can do about it
_NO_RESULT = {
    OutcomeStatus.LOST: (
        ExitCode.TIMEOUT,
        "a worker running this line died each time (killed, or out of memory?); "
        "try it alone with 'helm-cli explain', or with more memory per worker",
    ),
    OutcomeStatus.FAILED: (
        ExitCode.INTERNAL,
        "this is a bug in helm-cli; please report it with this line",
    ),
}


def run_request(request: ExplainRequest) -> Result:
    """One task, run where the executor puts it: the line's verdict and explain JSON."""
    try:
        report = run_explain(request)
    except HelmError as error:
        return {"ok": False, "exit_code": int(ExitCode.BAD_INPUT), "error": _error(error)}
    return {"ok": True, "exit_code": int(exit_code(report)), "result": explain_json(report)}


def _error(error: HelmError | LineError) -> dict[str, Any]:
    line = error if isinstance(error, LineError) else LineError.of(error)
    return asdict(line)


def _result(line: ManifestLine, manifest: str, outcome: Outcome[Result] | None) -> Result:
    head: Result = {"line": line.number}
    if line.id is not None:
        head["id"] = line.id
    if line.error is not None:
        return {
            **head,
            "ok": False,
            "exit_code": int(ExitCode.BAD_INPUT),
            "error": _error(line.error),
        }
    assert outcome is not None
    if outcome.value is not None:
        error = outcome.value.get("error")
        if isinstance(error, dict) and error.get("location") is None:  # e.g. -k 0: the line
            return {
                **head,
                **outcome.value,
                "error": {**error, "location": f"{manifest}:{line.number}"},
            }
        return {**head, **outcome.value}
    code, hint = _NO_RESULT[outcome.status]
    error = LineError(f"no result: {outcome.reason}", f"{manifest}:{line.number}", hint)
    return {**head, "ok": False, "exit_code": int(code), "error": asdict(error)}


@contextmanager
def _sigterm_interrupts() -> Iterator[None]:
    """SIGTERM (a CI job cancelled, a scheduler's kill) stops the batch the way Ctrl-C does."""

    def interrupt(signum: int, frame: FrameType | None) -> None:
        raise KeyboardInterrupt

    try:
        previous = signal.signal(signal.SIGTERM, interrupt)
    except ValueError:  # not the main thread: leave signals alone
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


class _Writer:
    """JSON lines, flushed one by one, so that whatever happens next nothing written is lost."""

    def __init__(self, out: TextIO) -> None:
        self.out = out
        self.results: list[Result] = []

    def write(self, result: Result) -> None:
        self.out.write(json.dumps(result) + "\n")
        self.out.flush()
        self.results.append(result)


def _run(
    lines: tuple[ManifestLine, ...], manifest: str, spec: ExecutorSpec, writer: _Writer
) -> None:
    """Run every line, writing results in order; on an interrupt, keep finished ones and raise."""
    reorder: Reorder[Result] = Reorder()
    tasks = [i for i, line in enumerate(lines) if line.request is not None]
    requests = [r for r in (line.request for line in lines) if r is not None]
    console = stderr()
    try:
        with (
            _sigterm_interrupts(),
            Progress(console=console, transient=True, disable=not console.is_terminal) as bar,
            open_executor(spec) as executor,
        ):
            progress = bar.add_task("explaining", total=len(lines))
            for position, line in enumerate(lines):
                if line.request is None:
                    _ready(reorder, position, _result(line, manifest, None), writer)
                    bar.advance(progress)
            if requests:
                seen = [p for r in requests for p in request_files(r) if os.path.exists(p)]
                executor.check_files(seen)
                stream = executor.map_completed(run_request, requests)
                try:
                    for outcome in stream:
                        position = tasks[outcome.index]
                        result = _result(lines[position], manifest, outcome)
                        _ready(reorder, position, result, writer)
                        bar.advance(progress)
                finally:
                    stream.close()  # cancels what is still running, before the executor closes
    except KeyboardInterrupt:
        for held in reorder.held():  # finished, but after a line that did not
            assert held.value is not None
            writer.write(held.value)
        raise


def _ready(reorder: Reorder[Result], position: int, result: Result, writer: _Writer) -> None:
    for ready in reorder.push(Outcome(position, OutcomeStatus.DONE, result)):
        assert ready.value is not None
        writer.write(ready.value)


def _write_atomically(path: str, text: str) -> None:
    temporary = Path(f"{path}.tmp{os.getpid()}")
    temporary.write_text(text, encoding="utf-8")
    os.replace(temporary, path)


@click.command("batch")
@click.argument("manifest", type=input_file)
@executor_options("lines")
@click.option(
    "--retries",
    type=click.IntRange(min=0),
    default=DEFAULT_RETRIES,
    show_default=True,
    help="Extra attempts for a line whose worker died (or that raised) before it is failed.",
)
@click.option("-o", "--output", metavar="FILE", help="Write JSON lines here instead of stdout.")
@click.option(
    "--expect",
    type=input_file,
    metavar="EXPECTED.jsonl",
    help="Compare results with these accepted ones; print what changed; exit 1 if anything did.",
)
@click.option(
    "--write-expected",
    metavar="FILE",
    help="Write this run's results as the accepted ones for --expect.",
)
@click.pass_context
@handle_errors
def batch_command(
    ctx: click.Context,
    manifest: str,
    jobs: int,
    scheduler: str | None,
    retries: int,
    output: str | None,
    expect: str | None,
    write_expected: str | None,
) -> int:
    """Run explain requests from a JSON-lines manifest, one JSON result per line, in order.

    Exit 0 if every line explained, else 1; with --expect, 0 if nothing changed, else 1;
    3 when interrupted (Ctrl-C, SIGTERM), keeping the finished lines.
    """
    check_executor_options(ctx, scheduler)
    if expect and write_expected:
        raise OptionError(
            "--expect and --write-expected exclude each other", None, "give one of them"
        )
    if output is not None:
        check_writable(output, "file", "-o/--output")
    if write_expected is not None:
        check_writable(write_expected, "file", "--write-expected")
    expected = parse_expected(read_text(expect), expect) if expect else None
    lines = read_manifest(manifest)
    spec = ExecutorSpec(jobs=jobs, scheduler=scheduler, retries=retries)
    out: TextIO = open(output, "w", encoding="utf-8") if output else sys.stdout  # noqa: SIM115
    writer = _Writer(out)
    try:
        _run(lines, manifest, spec, writer)
    except KeyboardInterrupt:
        click.echo(
            f"interrupted: kept the {len(writer.results)} finished line(s) of {len(lines)}, "
            "cancelled the rest",
            err=True,
        )
        return ExitCode.TIMEOUT
    finally:
        if output:
            out.close()
    if expected is not None:
        comparison = compare(expected, writer.results)
        click.echo(comparison_text(comparison, expect or ""), err=True)
        return ExitCode.OK if comparison.matches else ExitCode.NEGATIVE
    if write_expected:
        _write_atomically(write_expected, expected_text(writer.results))
        click.echo(f"wrote {write_expected} ({len(writer.results)} lines)", err=True)
        return ExitCode.OK
    all_ok = all(r["exit_code"] == ExitCode.OK for r in writer.results)
    return ExitCode.OK if all_ok else ExitCode.NEGATIVE
