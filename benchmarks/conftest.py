"""Benchmark collection (``bench_*.py``) and baseline/helm-cli ratios printed after the table.

``make bench`` runs ``pytest benchmarks --benchmark-enable --benchmark-only``; ``python_files``
in pyproject.toml only names ``test_*.py``, so the hook below collects the ``bench_*.py`` modules.
A benchmark records its median with the ``ratios`` fixture, and declares which pairs to compare;
the comparisons are printed once at the end, after pytest-benchmark's table.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pytest


def pytest_collect_file(file_path: Path, parent: pytest.Collector) -> pytest.Module | None:
    # a bench file named on the command line is collected by pytest itself: do not add it twice
    if (
        file_path.suffix == ".py"
        and file_path.name.startswith("bench_")
        and not parent.session.isinitpath(file_path)
    ):
        module: pytest.Module = pytest.Module.from_parent(parent, path=file_path)
        return module
    return None


@dataclass
class Ratios:
    """Medians of finished benchmarks, and (label, slower, faster) pairs to print as ratios."""

    medians: dict[str, float] = field(default_factory=dict)
    pairs: list[tuple[str, str, str]] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)

    def note(self, line: str) -> None:
        """A line printed after the ratios (counts and outcomes that are not times)."""
        self.notes.append(line)

    def record(self, name: str, benchmark: Any) -> None:
        """Keep ``benchmark``'s median under ``name`` (nothing when benchmarking is disabled)."""
        stats = getattr(benchmark, "stats", None)
        if stats is not None:
            self.medians[name] = stats.stats.median

    def compare(self, label: str, slower: str, faster: str) -> None:
        if (label, slower, faster) not in self.pairs:
            self.pairs.append((label, slower, faster))

    def lines(self) -> list[str]:
        out = []
        for label, slower, faster in self.pairs:
            if slower in self.medians and faster in self.medians:
                a, b = self.medians[slower], self.medians[faster]
                out.append(
                    f"{label}: {slower} {a * 1e6:,.1f} us / {faster} {b * 1e6:,.1f} us"
                    f" = {a / b:,.1f}x (medians)"
                )
        return out + self.notes


_RATIOS = pytest.StashKey[Ratios]()


def pytest_configure(config: pytest.Config) -> None:
    config.stash[_RATIOS] = Ratios()


@pytest.fixture(scope="session")
def ratios(request: pytest.FixtureRequest) -> Ratios:
    return request.config.stash[_RATIOS]


@pytest.hookimpl(trylast=True)
def pytest_terminal_summary(terminalreporter: Any, config: pytest.Config) -> None:
    lines = config.stash[_RATIOS].lines()
    if lines:
        terminalreporter.section("baseline / helm-cli (ratios of medians)")
        for line in lines:
            terminalreporter.write_line(line)
