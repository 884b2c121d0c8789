"""Shared fixtures: where the IPC benchmark data lives, and small helpers to load it."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent
DATA = REPO / "tests" / "data"
PLANS = DATA / "plans"


def benchmarks_root() -> Path:
    return Path(os.environ.get("HELM_BENCHMARKS", REPO.parent / "shared" / "benchmarks" / "ipc"))


def require_benchmarks() -> Path:
    root = benchmarks_root()
    if not (root / "rovers" / "domain.pddl").is_file():
        pytest.skip(f"IPC benchmarks not found at {root} (set HELM_BENCHMARKS)")
    return root


@pytest.fixture
def ipc() -> Path:
    """The IPC benchmark folder; tests using it skip with a reason when it is absent."""
    return require_benchmarks()


def ipc_problem_path(root: Path, domain: str, problem: str) -> tuple[Path, Path]:
    return root / domain / "domain.pddl", root / domain / f"{problem}.pddl"
