"""Where batch tasks run: this process, local worker processes, or a Dask cluster.

``open_executor(ExecutorSpec(...))`` picks the executor from the registry; every executor gives
the same outcomes for the same tasks, so results never depend on where they ran.
"""

from __future__ import annotations

from collections.abc import Callable

from helm_cli.executors.base import (
    DEFAULT_RETRIES,
    Executor,
    ExecutorError,
    ExecutorSpec,
    Outcome,
    OutcomeStatus,
    Reorder,
    in_order,
)
from helm_cli.executors.local import LocalExecutor


def _dask(spec: ExecutorSpec) -> Executor:
    from helm_cli.executors.cluster import DaskExecutor  # imports the optional 'distributed'

    return DaskExecutor.from_spec(spec)


EXECUTORS: dict[str, Callable[[ExecutorSpec], Executor]] = {
    "local": LocalExecutor.from_spec,
    "dask": _dask,
}


def open_executor(spec: ExecutorSpec) -> Executor:
    """An executor to use as a context manager; closing it stops the workers it started."""
    return EXECUTORS[spec.kind](spec)


__all__ = [
    "DEFAULT_RETRIES",
    "EXECUTORS",
    "Executor",
    "ExecutorError",
    "ExecutorSpec",
    "LocalExecutor",
    "Outcome",
    "OutcomeStatus",
    "Reorder",
    "in_order",
    "open_executor",
]
