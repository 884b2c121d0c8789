"""Benchmark suites by name (a registry, not an if-chain): which domains, problems and sizes."""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from helm_cli.errors import OptionError, SourceLocation


@dataclass(frozen=True)
class Suite:
    name: str
    domains: tuple[str, ...]
    max_problems: int  # per domain, in natural order
    foil_sizes: tuple[int, ...]  # |F|
    fraction: float  # ℙ: this fraction of the domain's predicates, seeded per problem
    methods: tuple[tuple[str, str], ...]  # (method, heuristic)
    description: str


SUITES: Mapping[str, Suite] = {
    "paper": Suite(
        name="paper",
        domains=("barman", "rovers", "satellite", "woodworking", "sokoban"),
        max_problems=30,
        foil_sizes=(1, 2, 4),
        fraction=0.5,
        methods=(("blind", ""), ("astar", "paper"), ("greedy", ""), ("ihs", "")),
        description="the HELM paper's Figure 3 table: five IPC domains, |F| = 1, 2, 4",
    ),
}

METHOD_LABELS: Mapping[str, str] = {
    "blind": "blind",
    "astar": "astar (paper heuristic)",
    "greedy": "greedy",
    "ihs": "ihs",
}


def _natural(name: str) -> list[int | str]:
    return [int(part) if part.isdigit() else part for part in re.split(r"(\d+)", name)]


@dataclass(frozen=True)
class ProblemRef:
    domain: str
    problem: str  # the file's stem
    domain_file: Path
    problem_file: Path


def discover(root: Path, suite: Suite, limit: int | None = None) -> tuple[ProblemRef, ...]:
    """Every problem of the suite's domains that exists, natural order, at most the suite's cap."""
    if not root.is_dir():
        raise OptionError(
            f"benchmark folder {root} not found",
            SourceLocation(str(root)),
            "set HELM_BENCHMARKS to the folder holding the IPC domains (barman/, rovers/, ...)",
        )
    cap = suite.max_problems if limit is None else min(limit, suite.max_problems)
    refs: list[ProblemRef] = []
    for domain in suite.domains:
        folder = root / domain
        domain_file = folder / "domain.pddl"
        if not domain_file.is_file():
            raise OptionError(
                f"domain '{domain}' not found in {root}",
                SourceLocation(str(domain_file)),
                f"the '{suite.name}' suite needs: {', '.join(suite.domains)}",
            )
        problems = sorted(
            (p for p in folder.glob("*.pddl") if p.name != "domain.pddl"),
            key=lambda p: _natural(p.stem),
        )
        refs.extend(ProblemRef(domain, p.stem, domain_file, p) for p in problems[:cap])
    return tuple(refs)
