"""Tasks on a Dask cluster (``distributed``): an existing scheduler, or a LocalCluster we start.

``distributed`` is the optional extra ``helm-cli[cluster]`` and is imported only here, when a
scheduler is asked for. Two kinds of fault are bounded by ``retries``:

- a task that raises is retried by Dask itself (``Client.map(..., retries=)``);
- a worker that dies while running a task makes the scheduler reschedule the task on another
  worker until ``distributed.scheduler.allowed-failures`` deaths, then fail it with
  ``KilledWorker``. That setting belongs to the scheduler: for ``local:N`` we start the scheduler
  with it set to ``retries`` and with ``worker-saturation`` 1.0, so that a worker holds only the
  task it runs and a death is charged to that task alone. A remote scheduler uses its own
  configuration (see the README for the environment variables to start it with).
"""

from __future__ import annotations

import logging
import os
from collections.abc import Callable, Sequence
from typing import Any, TypeVar

from helm_cli.executors.base import (
    DEFAULT_RETRIES,
    ExecutorBase,
    ExecutorError,
    ExecutorSpec,
    Outcome,
    Outcomes,
    OutcomeStatus,
    describe,
)

T = TypeVar("T")
R = TypeVar("R")

LOCAL = "local:"
CONNECT_TIMEOUT = "10s"
HINT = "give tcp://HOST:PORT of a running 'dask scheduler', or local:N for N local workers"


def _import_distributed() -> Any:
    try:
        import distributed
    except ImportError:
        raise ExecutorError(
            "--scheduler needs Dask's 'distributed', which is not installed",
            None,
            "pip install 'helm-cli[cluster]'",
        ) from None
    return distributed


def parse_local(address: str) -> int | None:
    """N for ``local:N``; None for any other address (which Dask itself then checks)."""
    if not address.startswith(LOCAL):
        return None
    text = address[len(LOCAL) :]
    if not text.isdigit() or int(text) < 1:
        raise ExecutorError(f"bad scheduler address '{address}'", None, HINT)
    return int(text)


def _missing(paths: Sequence[str]) -> list[str]:
    """Run on each worker: the paths it cannot read."""
    return [p for p in paths if not os.access(p, os.R_OK)]


class DaskExecutor(ExecutorBase):
    def __init__(self, address: str, retries: int = DEFAULT_RETRIES) -> None:
        distributed = _import_distributed()
        self.address = address
        self.retries = max(0, retries)
        self._cluster: Any = None
        workers = parse_local(address)
        try:
            if workers is not None:
                import dask

                settings = {
                    "distributed.scheduler.allowed-failures": self.retries,
                    "distributed.scheduler.worker-saturation": 1.0,
                }
                with dask.config.set(settings):
                    self._cluster = distributed.LocalCluster(
                        n_workers=workers,
                        threads_per_worker=1,
                        processes=True,
                        host="127.0.0.1",
                        dashboard_address=":0",  # any free port (its HTTP server always starts)
                        silence_logs=logging.CRITICAL,
                    )
                self._client = distributed.Client(self._cluster, set_as_default=False)
            else:
                self._client = distributed.Client(
                    address, timeout=CONNECT_TIMEOUT, set_as_default=False
                )
        except (OSError, ValueError, TypeError) as error:
            self.close()
            raise ExecutorError(
                f"cannot reach a Dask scheduler at '{address}': {describe(error)}", None, HINT
            ) from None

    @classmethod
    def from_spec(cls, spec: ExecutorSpec) -> DaskExecutor:
        assert spec.scheduler is not None
        return cls(spec.scheduler, spec.retries)

    @property
    def client(self) -> Any:
        return self._client

    def check_files(self, paths: Sequence[str]) -> None:
        """Fail early, and clearly, when a worker does not see the files the tasks will read."""
        unique = sorted(set(paths))
        if not unique:
            return
        for worker, missing in sorted(self._client.run(_missing, unique).items()):
            if missing:
                more = f" and {len(missing) - 1} more" if len(missing) > 1 else ""
                raise ExecutorError(
                    f"Dask worker {worker} cannot read {missing[0]}{more}",
                    None,
                    "workers read the manifest's files by path: run them where the same "
                    "files exist at the same absolute paths (a shared or copied folder)",
                )

    def map_completed(self, fn: Callable[[T], R], items: Sequence[T]) -> Outcomes[R]:
        distributed = _import_distributed()
        from distributed.scheduler import KilledWorker

        futures = self._client.map(
            fn, list(items), retries=self.retries, pure=False, key=f"helm-{fn.__name__}"
        )
        position = {future.key: index for index, future in enumerate(futures)}
        finished: set[str] = set()
        try:
            # with_results: the results come with the completions, not one round trip each
            done = distributed.as_completed(
                futures, loop=self._client.loop, with_results=True, raise_errors=False
            )
            for future, result in done:
                index = position[future.key]
                finished.add(future.key)
                succeeded = future.status == "finished"
                # the result is here now: free the worker's copy, which a worker's death would
                # otherwise make Dask recompute
                future.release()
                if succeeded:
                    yield Outcome(index, OutcomeStatus.DONE, result)
                    continue
                error = result[1] if isinstance(result, tuple) else result  # (type, value, tb)
                if isinstance(error, KilledWorker):
                    attempts = error.allowed_failures + 1
                    reason = f"its worker died ({attempts} attempts, each on another worker)"
                    yield Outcome(index, OutcomeStatus.LOST, reason=reason)
                else:
                    reason = f"{describe(error)} ({self.retries + 1} attempts)"
                    yield Outcome(index, OutcomeStatus.FAILED, reason=reason)
        finally:
            pending = [f for f in futures if f.key not in finished]
            if pending:
                self._client.cancel(pending)

    def close(self) -> None:
        client = getattr(self, "_client", None)
        if client is not None:
            client.close()
            self._client = None
        if self._cluster is not None:
            self._cluster.close()
            self._cluster = None
