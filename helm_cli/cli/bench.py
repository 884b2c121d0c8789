"""`helm-cli bench --suite paper`: the paper's evaluation table over the IPC benchmarks."""

from __future__ import annotations

import os
import time
from pathlib import Path

import click
from rich.progress import Progress

from helm_cli.benchmarks.outputs import write_outputs
from helm_cli.benchmarks.records import RunStatus
from helm_cli.benchmarks.render import SCHEMA, rows_json
from helm_cli.benchmarks.runner import BenchConfig, run_suite
from helm_cli.benchmarks.sources import cached_plan, library_foils, planner_available, planner_plan
from helm_cli.benchmarks.suites import SUITES, discover
from helm_cli.benchmarks.summary import summarise
from helm_cli.cli.common import (
    ExitCode,
    check_executor_options,
    emit_json,
    executor_options,
    handle_errors,
    json_option,
    stderr,
)
from helm_cli.errors import OptionError
from helm_cli.executors import ExecutorSpec
from helm_cli.outputs import check_writable

DEFAULT_BENCHMARKS = "../shared/benchmarks/ipc"


def _ints(text: str, option: str) -> tuple[int, ...]:
    try:
        values = tuple(int(x) for x in text.split(",") if x.strip())
    except ValueError:
        raise OptionError(
            f"{option} must be a comma-separated list of integers", None, "e.g. 1,2,4"
        ) from None
    if not values or min(values) < 1:
        raise OptionError(f"{option} needs positive integers", None, "e.g. 1,2,4")
    return tuple(dict.fromkeys(values))


def _methods(text: str, suite_methods: tuple[tuple[str, str], ...]) -> tuple[tuple[str, str], ...]:
    known = dict(suite_methods)
    chosen = []
    for name in (x.strip() for x in text.split(",") if x.strip()):
        if name not in known:
            raise OptionError(f"unknown method '{name}'", None, f"choose from: {', '.join(known)}")
        chosen.append((name, known[name]))
    if not chosen:
        raise OptionError("--methods lists no method", None, f"e.g. {','.join(known)}")
    return tuple(dict.fromkeys(chosen))


@click.command("bench")
@click.option("--suite", type=click.Choice(sorted(SUITES)), default="paper", show_default=True)
@click.option("--problems", type=click.IntRange(min=1), help="At most N problems per domain.")
@click.option("--foils", "foils", default="1,2,4", show_default=True, help="Foil set sizes |F|.")
@click.option(
    "--methods", default="blind,astar,greedy,ihs", show_default=True, help="Methods to run."
)
@click.option(
    "--timeout",
    type=click.FloatRange(min=0),
    default=60.0,
    show_default=True,
    help="Per run, s (0: no limit).",
)
@executor_options("problems")
@click.option("--seed", type=int, default=0, show_default=True, help="Seeds ℙ and the foils.")
@click.option(
    "--out",
    metavar="DIR",
    default="bench-out",
    show_default=True,
    help="Folder for table.md, runs.csv, runs.json, greedy.png (created if needed).",
)
@click.option(
    "--plans",
    type=click.Path(file_okay=False),
    help="Stored robot plans DOMAIN/PROBLEM.plan, used where they exist.",
)
@click.option(
    "--plan-timeout",
    type=click.FloatRange(min=1),
    default=120.0,
    show_default=True,
    help="Planner limit per robot plan, s.",
)
@json_option
@click.pass_context
@handle_errors
def bench_command(
    ctx: click.Context,
    suite: str,
    problems: int | None,
    foils: str,
    methods: str,
    timeout: float,
    jobs: int,
    scheduler: str | None,
    seed: int,
    out: str,
    plans: str | None,
    plan_timeout: float,
    as_json: bool,
) -> int:
    """Run a benchmark suite; write table.md, runs.csv, runs.json and greedy.png into --out."""
    check_executor_options(ctx, scheduler)
    chosen = SUITES[suite]
    sizes = _ints(foils, "--foils")
    picked = _methods(methods, chosen.methods)
    check_writable(out, "folder", "--out")  # before hours of runs, not after
    root = Path(os.environ.get("HELM_BENCHMARKS", DEFAULT_BENCHMARKS))
    refs = discover(root, chosen, problems)
    out_dir = Path(out)
    stored = Path(plans) if plans else None
    missing = [
        r
        for r in refs
        if cached_plan(r.domain_file, r.problem_file, stored, out_dir / "plans") is None
    ]
    if missing and not planner_available():
        raise OptionError(
            f"{len(missing)} problem(s) have no stored robot plan and the planner is not installed",
            None,
            "install the optional planners: pip install 'helm-cli[planners]', or pass --plans DIR",
        )
    config = BenchConfig(
        suite=chosen,
        foil_sizes=sizes,
        methods=picked,
        timeout=timeout,
        seed=seed,
        out=out_dir,
        plan_source=planner_plan,
        foil_source=library_foils,
        plans=stored,
        plan_timeout=plan_timeout,
    )
    console = stderr()
    started = time.monotonic()
    load = os.getloadavg()[0]
    with Progress(console=console, transient=True, disable=not console.is_terminal) as progress:
        task = progress.add_task(f"bench {suite}", total=len(refs))
        spec = ExecutorSpec(jobs=jobs, scheduler=scheduler, retries=1)
        records = run_suite(config, refs, spec, lambda ref: progress.advance(task))
    wall = time.monotonic() - started
    names = [m for m, _ in picked]
    rows = summarise(records, chosen.domains, sizes, names)
    where = f"--scheduler {scheduler}" if scheduler else f"--jobs {jobs}"
    limit = f"--timeout {timeout:g} s per run" if timeout > 0 else "no time limit (--timeout 0)"
    conditions = (
        f"{len(refs)} problems, |F| = {', '.join(map(str, sizes))}, methods {', '.join(names)}"
        f" (astar with the paper's heuristic), {limit}, {where},"
        f" --seed {seed}; wall time {wall:.1f} s including robot plans and foil generation,"
        f" on {os.cpu_count()} cores (load average {load:.2f} at the start)."
    )
    settings = {
        "suite": suite,
        "problems": problems,
        "foils": list(sizes),
        "methods": [{"method": m, "heuristic": h or None} for m, h in picked],
        "timeout": timeout,
        "jobs": jobs,
        "scheduler": scheduler,
        "seed": seed,
        "plans": plans,
        "benchmarks": str(root),
    }
    written = write_outputs(out_dir, records, rows, names, settings, conditions)
    timeouts = sum(r.status is RunStatus.TIMEOUT for r in records)
    errors = sorted(
        {(r.domain, r.problem, r.message) for r in records if r.status is RunStatus.ERROR}
    )
    if as_json:
        emit_json(
            {
                "schema": SCHEMA,
                "out": str(out_dir),
                "files": [str(f) for f in written.files],
                "plot_missing": written.plot_missing or None,
                "runs": len(records),
                "timeouts": timeouts,
                "errors": [{"domain": d, "problem": p, "reason": m} for d, p, m in errors],
                "wall_seconds": wall,
                "config": settings,
                "rows": rows_json(rows),
            }
        )
    else:
        click.echo((out_dir / "table.md").read_text(encoding="utf-8"), nl=False)
        click.echo(f"wrote {', '.join(str(f) for f in written.files)}", err=True)
    if written.plot_missing:
        click.echo(f"note: {written.plot_missing}", err=True)
    for domain, problem, reason in errors:
        click.echo(f"error: {domain}/{problem} failed: {reason}", err=True)
    click.echo(f"{len(records)} runs, {timeouts} timeout(s), {wall:.1f} s wall", err=True)
    return ExitCode.NEGATIVE if errors else ExitCode.OK
