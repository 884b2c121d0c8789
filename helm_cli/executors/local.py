"""Tasks in this process (one job, in a worker thread) or in a pool of local processes (several).

A worker process that dies breaks Python's whole pool, and every task in flight is lost with
it, so a death cannot be pinned on one task when several were running. Those tasks become
*suspects* and are re-run one at a time: a second death is then that task's own, and only a
task's own deaths (or exceptions) count against its retries. (Tasks merely queued in the pool
when it broke are suspects too, never charged.) Innocent neighbours of a task
that kills its worker therefore never run out of retries, and no line is lost.
"""

from __future__ import annotations

import multiprocessing
import queue
import signal
import threading
from collections import deque
from collections.abc import Callable, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from typing import TypeVar

from helm_cli.executors.base import (
    DEFAULT_RETRIES,
    ExecutorBase,
    ExecutorSpec,
    Outcome,
    Outcomes,
    OutcomeStatus,
    describe,
)

T = TypeVar("T")
R = TypeVar("R")

WORKER_DIED = "its worker process died"


def _ignore_interrupts() -> None:
    """Ctrl-C reaches the whole process group; only the parent decides what to cancel."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


class LocalExecutor(ExecutorBase):
    def __init__(self, jobs: int = 1, retries: int = DEFAULT_RETRIES) -> None:
        self.jobs = max(1, jobs)
        self.retries = max(0, retries)

    @classmethod
    def from_spec(cls, spec: ExecutorSpec) -> LocalExecutor:
        return cls(spec.jobs, spec.retries)

    def map_completed(self, fn: Callable[[T], R], items: Sequence[T]) -> Outcomes[R]:
        if self.jobs == 1 or len(items) <= 1:
            return self._serial(fn, items)
        return self._pool(fn, items)

    def _serial(self, fn: Callable[[T], R], items: Sequence[T]) -> Outcomes[R]:
        """One task after another, in a thread of this process rather than the main thread.

        python-sat, in the main thread, swaps in its own SIGINT handler while MiniSat solves
        and longjmps out of the solver on Ctrl-C, which can leave it corrupt (a batch died of
        SIGSEGV that way). In a worker thread it leaves signals alone: the main thread gets the
        KeyboardInterrupt, and the worker, a daemon, stops after its current task.
        """
        results: queue.SimpleQueue[Outcome[R]] = queue.SimpleQueue()
        stop = threading.Event()

        def work() -> None:
            for index, item in enumerate(items):
                if stop.is_set():
                    return
                try:
                    results.put(self._attempts(fn, item, index))
                except BaseException as error:  # SystemExit in a task: report, keep going
                    results.put(_failed(index, describe(error), 1))

        thread = threading.Thread(target=work, name="helm-cli-task", daemon=True)
        thread.start()
        try:
            for _ in items:
                yield results.get()
        finally:
            stop.set()

    def _attempts(self, fn: Callable[[T], R], item: T, index: int) -> Outcome[R]:
        for attempt in range(self.retries + 1):
            try:
                return Outcome(index, OutcomeStatus.DONE, fn(item))
            except Exception as error:
                if attempt == self.retries:
                    return _failed(index, describe(error), attempt + 1)
        raise AssertionError("unreachable")  # the loop returns on its last attempt

    def _pool(self, fn: Callable[[T], R], items: Sequence[T]) -> Outcomes[R]:
        queue = deque(range(len(items)))
        failures = [0] * len(items)
        suspects: set[int] = set()
        running: dict[Future[R], int] = {}
        pool = _new_pool(self.jobs)

        def settle(future: Future[R], lost: list[int], retry: list[int]) -> Outcome[R] | None:
            """The outcome of a finished future, or None when it is to be run again."""
            index = running.pop(future)
            if future.cancelled():  # queued in a pool we stopped: it never ran
                retry.append(index)
                return None
            error = future.exception()
            if error is None:
                suspects.discard(index)
                return Outcome(index, OutcomeStatus.DONE, future.result())
            if isinstance(error, BrokenProcessPool):
                lost.append(index)
                return None
            failures[index] += 1
            if failures[index] > self.retries:
                return _failed(index, describe(error), failures[index])
            retry.append(index)
            return None

        try:
            while queue or running:
                broken = False
                while queue and len(running) < 2 * self.jobs:  # one queued behind each worker
                    if queue[0] in suspects and running:
                        break  # a suspect runs alone, so that its death is its own
                    index = queue.popleft()
                    try:
                        running[pool.submit(fn, items[index])] = index
                    except BrokenProcessPool:  # it broke since the last wait
                        queue.appendleft(index)
                        broken = True
                        break
                    if index in suspects:
                        break
                if not broken:
                    wait(running, return_when=FIRST_COMPLETED)
                lost: list[int] = []
                retry: list[int] = []
                for future in sorted((f for f in running if f.done()), key=running.__getitem__):
                    outcome = settle(future, lost, retry)
                    if outcome is not None:
                        yield outcome
                if lost or broken:
                    # the pool is gone: settle everything still in flight, then start a new one
                    _terminate(pool)
                    for future in sorted(running, key=running.__getitem__):
                        outcome = settle(future, lost, retry)
                        if outcome is not None:
                            yield outcome
                    pool = _new_pool(self.jobs)
                    if len(lost) == 1:
                        index = lost[0]
                        failures[index] += 1
                        if failures[index] > self.retries:
                            yield _failed(index, WORKER_DIED, failures[index], OutcomeStatus.LOST)
                        else:
                            retry.append(index)
                    else:
                        suspects.update(lost)
                        retry += lost
                queue.extendleft(sorted(retry, reverse=True))
        finally:
            for future in running:
                future.cancel()
            _terminate(pool)


def _failed(
    index: int, reason: str, attempts: int, status: OutcomeStatus = OutcomeStatus.FAILED
) -> Outcome[R]:
    tries = "attempt" if attempts == 1 else "attempts"
    return Outcome(index, status, reason=f"{reason} ({attempts} {tries})")


def _new_pool(jobs: int) -> ProcessPoolExecutor:
    # forkserver: forking the caller (which may run a progress thread) is unsafe; spawn is slower
    context = multiprocessing.get_context("forkserver")
    return ProcessPoolExecutor(jobs, mp_context=context, initializer=_ignore_interrupts)


def _terminate(pool: ProcessPoolExecutor) -> None:
    """Stop now: running tasks are abandoned (an interrupt, or a pool already broken).

    ``ProcessPoolExecutor`` only gained ``terminate_workers`` in Python 3.14; before that the
    processes are reached through its ``_processes`` table.
    """
    processes = getattr(pool, "_processes", None) or {}
    for process in list(processes.values()):
        if process.is_alive():
            process.terminate()
    pool.shutdown(wait=True, cancel_futures=True)
