#!/usr/bin/env python3
"""Generate IPC-format plan files used as test data for helm-cli.

Plans are produced through unified-planning's engine interface with Fast
Downward (``fast-downward``, i.e. the ``lama-first`` alias) and written to
``<out>/<domain>/<problem-stem>.plan`` in the Fast Downward ``sas_plan``
format::

    (navigate rover0 waypoint3 waypoint0)
    ...
    ; cost = 10 (unit cost)

Every written file is parsed back and checked with unified-planning's
``sequential_plan_validator``.  A ``README.md`` summarising all plan files in
``<out>`` is (re)generated at the end.

The benchmark PDDL files are only read, never copied.  Their location is
``--benchmarks``, defaulting to ``$HELM_BENCHMARKS`` or
``<repo root>/../shared/benchmarks/ipc``.
"""

from __future__ import annotations

import argparse
import os
import re
import sys
import time
import warnings
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import unified_planning
from unified_planning.engines import PlanGenerationResultStatus, ValidationResultStatus
from unified_planning.io import PDDLReader
from unified_planning.model import Problem
from unified_planning.plans import SequentialPlan
from unified_planning.shortcuts import OneshotPlanner, PlanValidator, get_environment

REPO_ROOT = Path(__file__).resolve().parents[1]
DOMAINS: tuple[str, ...] = ("barman", "rovers", "satellite", "sokoban", "woodworking")
# ADL domains (../shared/benchmarks/ipc-adl) whose first problems get plans with --adl
ADL_DOMAINS: tuple[str, ...] = (
    "airport-adl",
    "miconic-fulladl",
    "schedule",
    "assembly",
    "openstacks-opt08-adl",
    "trucks",
)
ADL_PROBLEMS = 3  # openstacks and trucks: as many of these as Fast Downward solves in time
PLANNER = "fast-downward"
VALIDATOR = "sequential_plan_validator"
TIMEOUT = 120.0

# UP's Fast Downward engine warns that it cannot tell whether FD supports the
# problem kind (e.g. woodworking's fluent-valued action costs); it is harmless.
warnings.filterwarnings("ignore", message=".*cannot establish whether Fast Downward can solve.*")
get_environment().credits_stream = None

NAME_RE = re.compile(r"[a-z][a-z0-9_\-]*")


@dataclass
class PlanFile:
    """A plan written to disk."""

    domain: str
    problem: str
    steps: int
    cost_line: str | None
    path: Path
    seconds: float


@dataclass
class Report:
    """Everything worth telling the user at the end of a run."""

    written: dict[tuple[str, str], PlanFile] = field(default_factory=dict)
    skipped: list[str] = field(default_factory=list)
    name_issues: list[str] = field(default_factory=list)
    invalid: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)


def default_benchmarks() -> Path:
    env = os.environ.get("HELM_BENCHMARKS")
    return Path(env) if env else (REPO_ROOT / ".." / "shared" / "benchmarks" / "ipc").resolve()


def problem_files(bench: Path, domain: str) -> list[Path]:
    """All problem files of a domain (every .pddl except domain.pddl), sorted by name."""
    return sorted(p for p in (bench / domain).glob("*.pddl") if p.name != "domain.pddl")


def pddl_names(*paths: Path) -> set[str]:
    """All lower-cased identifiers occurring in the given PDDL files (comments stripped)."""
    names: set[str] = set()
    for path in paths:
        text = re.sub(r";[^\n]*", "", path.read_text()).lower()
        names.update(NAME_RE.findall(text))
    return names


def original_name(up_name: str, known: set[str], what: str, report: Report) -> str:
    """Map a name as UP reports it back to the name used in the PDDL text.

    UP lower-cases names (PDDL is case-insensitive) and may sanitise others;
    we accept a name only if it occurs in the PDDL text, trying a few simple
    inverse renamings otherwise.
    """
    name = up_name.lower()
    if name in known:
        return name
    for cand in (name.replace("_", "-"), name.replace("-", "_"), re.sub(r"_\d+$", "", name)):
        if cand in known:
            issue = f"{what} {up_name!r} renamed by UP; mapped back to {cand!r}"
            if issue not in report.name_issues:
                report.name_issues.append(issue)
            return cand
    raise ValueError(f"{what} {up_name!r} does not occur in the PDDL files")


def has_action_costs(domain_file: Path) -> bool:
    return ":action-costs" in domain_file.read_text().lower()


def validate(problem: Problem, plan: SequentialPlan) -> tuple[bool, int | None]:
    """Validate ``plan``; return (valid, metric value or None)."""
    with PlanValidator(name=VALIDATOR) as validator:
        res = validator.validate(problem, plan)
    metric: int | None = None
    if res.metric_evaluations:
        value = next(iter(res.metric_evaluations.values()))
        metric = int(value) if float(value).is_integer() else None
    return res.status == ValidationResultStatus.VALID, metric


def plan_lines(
    plan: SequentialPlan, action_names: set[str], object_names: set[str], report: Report
) -> list[str]:
    lines: list[str] = []
    for ai in plan.actions:
        act = original_name(ai.action.name, action_names, "action", report)
        args = [original_name(str(p), object_names, "object", report) for p in ai.actual_parameters]
        lines.append("(" + " ".join([act, *args]) + ")")
    return lines


def solve_and_write(
    bench: Path, out: Path, domain: str, problem_path: Path, report: Report, timeout: float
) -> PlanFile | None:
    """Plan one problem and write its plan file; return None if it was skipped."""
    key = (domain, problem_path.stem)
    if key in report.written:
        return report.written[key]
    label = f"{domain}/{problem_path.stem}"
    domain_path = bench / domain / "domain.pddl"
    start = time.monotonic()
    try:
        problem = PDDLReader().parse_problem(str(domain_path), str(problem_path))
    except Exception as exc:  # any reader failure means "skip"
        msg = f"{label}: UP PDDLReader failed: {type(exc).__name__}: {exc}"
        print(f"  SKIP {msg}")
        report.skipped.append(msg)
        return None
    with OneshotPlanner(name=PLANNER) as planner:
        res = planner.solve(problem, timeout=timeout)
    seconds = time.monotonic() - start
    if res.status == PlanGenerationResultStatus.TIMEOUT or res.plan is None:
        why = "timeout" if res.status == PlanGenerationResultStatus.TIMEOUT else res.status.name
        msg = f"{label}: no plan ({why} after {seconds:.0f}s, limit {timeout:.0f}s)"
        print(f"  SKIP {msg}")
        report.skipped.append(msg)
        return None
    assert isinstance(res.plan, SequentialPlan)

    action_names = pddl_names(domain_path)
    object_names = pddl_names(domain_path, problem_path)
    lines = plan_lines(res.plan, action_names, object_names, report)
    steps = len(lines)
    valid, metric = validate(problem, res.plan)
    if not valid:
        report.invalid.append(f"{label}: planner's own plan did not validate")
    if not has_action_costs(domain_path):
        cost_line: str | None = f"; cost = {steps} (unit cost)"
    elif metric is not None:
        cost_line = f"; cost = {metric} (general cost)"
    else:
        cost_line = None
        report.notes.append(f"{label}: could not compute action cost; cost line omitted")

    path = out / domain / f"{problem_path.stem}.plan"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines + ([cost_line] if cost_line else [])) + "\n")
    pf = PlanFile(domain, problem_path.stem, steps, cost_line, path, seconds)
    report.written[key] = pf
    cost_text = cost_line or "no cost line"
    print(f"  wrote {path.relative_to(out)}: {steps} steps, {cost_text} ({seconds:.1f}s)")
    return pf


def search(
    bench: Path,
    out: Path,
    domain: str,
    candidates: Iterable[Path],
    accept: Callable[[PlanFile], bool],
    wanted: int,
    report: Report,
    timeout: float,
    closest: Callable[[PlanFile], float] | None = None,
) -> list[PlanFile]:
    """Plan candidates in order until ``wanted`` plans satisfy ``accept``.

    Plans that do not satisfy ``accept`` are removed again (unless an earlier
    phase already needed them).  If none is accepted and ``closest`` is given,
    the rejected plan minimising ``closest`` is kept instead.
    """
    found: list[PlanFile] = []
    rejected: list[PlanFile] = []
    for problem_path in candidates:
        if len(found) >= wanted:
            break
        existed = (domain, problem_path.stem) in report.written
        pf = solve_and_write(bench, out, domain, problem_path, report, timeout)
        if pf is None:
            continue
        if accept(pf):
            found.append(pf)
        elif not existed:
            print(f"    ({pf.steps} steps: outside the wanted range)")
            rejected.append(pf)
    if not found and closest is not None and rejected:
        found.append(min(rejected, key=closest))
    for pf in rejected:
        if pf not in found:
            pf.path.unlink()
            del report.written[(pf.domain, pf.problem)]
    return found


def by_stem(bench: Path, domain: str, stems: Sequence[str]) -> list[Path]:
    paths = {p.stem: p for p in problem_files(bench, domain)}
    return [paths[s] for s in stems if s in paths]


def after(bench: Path, domain: str, stem: str) -> list[Path]:
    return [p for p in problem_files(bench, domain) if p.stem > stem]


def verify_files(bench: Path, out: Path, report: Report) -> dict[Path, str]:
    """Parse every plan file in ``out`` back with UP and validate it."""
    statuses: dict[Path, str] = {}
    for path in sorted(out.glob("*/*.plan")):
        domain = path.parent.name
        if not (bench / domain).is_dir():
            continue  # a plan of the other benchmark set (IPC STRIPS or ADL)
        problem_path = bench / domain / f"{path.stem}.pddl"
        reader = PDDLReader()
        problem = reader.parse_problem(str(bench / domain / "domain.pddl"), str(problem_path))
        plan = reader.parse_plan(problem, str(path))
        with PlanValidator(name=VALIDATOR) as validator:
            status = validator.validate(problem, plan).status
        statuses[path] = status.name
        if status != ValidationResultStatus.VALID:
            report.invalid.append(f"{domain}/{path.stem}: plan file is {status.name}")
    return statuses


def read_plan_file(path: Path) -> tuple[int, str | None]:
    lines = [ln.strip() for ln in path.read_text().splitlines() if ln.strip()]
    steps = sum(1 for ln in lines if ln.startswith("("))
    cost = next((ln for ln in lines if ln.startswith("; cost")), None)
    return steps, cost


def write_readme(out: Path) -> None:
    rows = []
    for path in sorted(out.glob("*/*.plan")):
        steps, cost = read_plan_file(path)
        rows.append(
            f"| {path.parent.name} | {path.stem} | {steps} | `{cost}` |"
            if cost
            else f"| {path.parent.name} | {path.stem} | {steps} | (none) |"
        )
    text = (
        "# Test plans\n\n"
        "These plans were generated by `scripts/make_plans.py` from the IPC benchmark files "
        "(not stored in this repository) using unified-planning "
        f'{unified_planning.__version__}\'s `OneshotPlanner(name="{PLANNER}")` '
        "(up-fast-downward, Fast Downward `lama-first`, 120 s limit per problem), with "
        "action and object names written exactly as in the PDDL files, lower-cased. "
        "Each file is in Fast Downward `sas_plan` format, ends with the cost line "
        "(`unit cost` = number of steps; `general cost` = the `total-cost` metric as "
        f"evaluated by UP's `{VALIDATOR}`), and was checked VALID with that validator. "
        "Plans are satisficing, not optimal.\n\n"
        "| domain | problem | steps | cost line |\n"
        "|---|---|---|---|\n" + "\n".join(rows) + "\n"
    )
    (out / "README.md").write_text(text)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument(
        "--out",
        type=Path,
        default=REPO_ROOT / "tests" / "data" / "plans",
        help="output directory (default: tests/data/plans)",
    )
    parser.add_argument(
        "--benchmarks",
        type=Path,
        default=default_benchmarks(),
        help="IPC benchmark root (default: $HELM_BENCHMARKS or ../shared/benchmarks/ipc)",
    )
    parser.add_argument(
        "--timeout",
        type=float,
        default=TIMEOUT,
        help="planner timeout per problem in seconds (default: 120)",
    )
    parser.add_argument(
        "--adl",
        action="store_true",
        help="plan the first problems of the ADL domains instead "
        "(benchmarks default: $HELM_BENCHMARKS_ADL or the ipc-adl folder beside ipc)",
    )
    args = parser.parse_args(argv)
    bench: Path = args.benchmarks.resolve()
    out: Path = args.out.resolve()
    timeout: float = args.timeout
    report = Report()
    t0 = time.monotonic()
    if args.adl:
        adl = Path(os.environ.get("HELM_BENCHMARKS_ADL", str(bench.parent / "ipc-adl")))
        return adl_plans(adl.resolve(), out, report, timeout, t0)

    print("[1] first three problems of each domain")
    for domain in DOMAINS:
        for problem_path in problem_files(bench, domain)[:3]:
            solve_and_write(bench, out, domain, problem_path, report, timeout)

    print("[2] rovers problem with ~30 steps (28-34)")
    rovers_cands = by_stem(bench, "rovers", [f"p{i:02d}" for i in range(5, 16)])
    rovers30 = search(
        bench,
        out,
        "rovers",
        rovers_cands,
        lambda pf: 28 <= pf.steps <= 34,
        1,
        report,
        timeout,
        closest=lambda pf: abs(pf.steps - 30),
    )
    if rovers30:
        chosen = f"{rovers30[0].problem} ({rovers30[0].steps} steps)"
        print(f"  -> rovers ~30-step plan: {chosen}")
        report.notes.append(f"rovers ~30-step plan: {chosen}")
        if not 28 <= rovers30[0].steps <= 34:
            report.notes.append("rovers: no problem in p05..p15 gave 28-34 steps; kept the closest")
    else:
        report.notes.append("rovers: no ~30-step plan found in p05..p15")

    print("[3] barman and sokoban plans of 50-150 steps")

    def in_range(pf: PlanFile) -> bool:
        return 50 <= pf.steps <= 150

    for domain, cands in (
        ("barman", after(bench, "barman", "pfile01-999")),
        ("sokoban", by_stem(bench, "sokoban", [f"p{i:02d}" for i in range(5, 21)])),
    ):
        found = search(bench, out, domain, cands, in_range, 2, report, timeout)
        print(f"  -> {domain}: {', '.join(f'{pf.problem} ({pf.steps})' for pf in found) or 'none'}")
        if len(found) < 2:
            report.notes.append(f"{domain}: only {len(found)} plan(s) of 50-150 steps found")

    print("[4] large problems for benchmarks")
    solve_and_write(bench, out, "rovers", bench / "rovers" / "p40.pddl", report, timeout)
    sat = problem_files(bench, "satellite")
    sat_order = by_stem(bench, "satellite", ["p36-HC-pfile16", "p20-pfile20"])
    sat_order += [p for p in reversed(sat) if p.stem < "p20" and p not in sat_order]
    for problem_path in sat_order:
        if solve_and_write(bench, out, "satellite", problem_path, report, timeout):
            print(f"  -> largest satellite solved: {problem_path.stem}")
            break

    print("[5] validating plan files")
    statuses = verify_files(bench, out, report)
    for path, status in statuses.items():
        print(f"  {path.relative_to(out)}: {status}")
    write_readme(out)

    print(f"\nDone in {time.monotonic() - t0:.0f}s; {len(report.written)} plans written this run.")
    for title, items in (
        ("Skipped", report.skipped),
        ("Name mapping", report.name_issues),
        ("NOT VALID", report.invalid),
        ("Notes", report.notes),
    ):
        print(f"{title}: {'none' if not items else ''}")
        for item in items:
            print(f"  - {item}")
    return 1 if report.invalid else 0


def adl_plans(bench: Path, out: Path, report: Report, timeout: float, t0: float) -> int:
    print("[adl] first problems of the ADL domains")
    for domain in ADL_DOMAINS:
        for problem_path in problem_files(bench, domain)[:ADL_PROBLEMS]:
            solve_and_write(bench, out, domain, problem_path, report, timeout)
    # longer schedule plans for the benchmarks (the first problems need two steps)
    for stem in ("probschedule-5-0",):
        solve_and_write(
            bench, out, "schedule", bench / "schedule" / f"{stem}.pddl", report, timeout
        )
    statuses = verify_files(bench, out, report)
    for path, status in statuses.items():
        print(f"  {path.relative_to(out)}: {status}")
    write_readme(out)
    print(f"\nDone in {time.monotonic() - t0:.0f}s; {len(report.written)} plans written this run.")
    for item in report.skipped + report.invalid + report.notes:
        print(f"  - {item}")
    return 1 if report.invalid else 0


if __name__ == "__main__":
    sys.exit(main())
