"""Shared fixtures: where the IPC benchmark data lives, and small helpers to load it."""

from __future__ import annotations

import os
from collections.abc import Iterator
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


@pytest.fixture(autouse=True, scope="session")
def _private_caches(tmp_path_factory: pytest.TempPathFactory) -> Iterator[None]:
    """Tests never touch the user's helm-cli caches, and load every task afresh (the task
    cache is on only where it is the subject: tests/test_caches.py, tests/test_startup.py)."""
    patch = pytest.MonkeyPatch()
    patch.setenv("HELM_CLI_CACHE_DIR", str(tmp_path_factory.mktemp("helm-cli-cache")))
    patch.setenv("HELM_CLI_TASK_CACHE", "0")
    yield
    patch.undo()


def default_sigint() -> None:
    """``preexec_fn`` for processes a test interrupts: a shell's background job (``make test &``,
    some CI runners) starts with SIGINT ignored, and a child inherits that, so Ctrl-C would never
    reach it. The child gets the default disposition, as it would from a terminal."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_DFL)
