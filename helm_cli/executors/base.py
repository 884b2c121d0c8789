"""What every executor promises: outcomes per input item, failures reported, never raised.

A batch is a list of independent tasks. Executors differ in where the tasks run (this process,
local worker processes, a Dask cluster) but not in what comes back: one ``Outcome`` per item,
carrying either the function's value or the reason it produced none (its worker died too often,
or it raised). Callers that need input order (JSON lines, tables) put the completion stream
through ``Reorder``; callers that show progress count completions as they come.
"""

from __future__ import annotations

from collections.abc import Callable, Generator, Iterable, Sequence
from dataclasses import dataclass
from enum import Enum
from typing import Generic, Protocol, TypeAlias, TypeVar

from helm_cli.errors import HelmError

T = TypeVar("T")
R = TypeVar("R")

DEFAULT_RETRIES = 2


class OutcomeStatus(Enum):
    DONE = "done"  # the function returned; ``value`` is its result
    FAILED = "failed"  # it raised on every attempt; ``reason`` has the last exception
    LOST = "lost"  # its worker died on every attempt (killed, out of memory, crashed)


@dataclass(frozen=True)
class Outcome(Generic[R]):
    index: int  # position of the item in the input sequence
    status: OutcomeStatus
    value: R | None = None
    reason: str = ""

    @property
    def done(self) -> bool:
        return self.status is OutcomeStatus.DONE


Outcomes: TypeAlias = Generator[Outcome[R], None, None]
"""A stream of outcomes; closing it (``.close()``) cancels the tasks that have not finished."""


@dataclass(frozen=True)
class ExecutorSpec:
    """Where a batch runs: ``scheduler`` (a Dask address or ``local:N``) or ``jobs`` processes.

    ``retries`` bounds the extra attempts of one task, whether it raised or its worker died, so a
    task runs at most ``retries + 1`` times before it is reported failed.
    """

    jobs: int = 1
    scheduler: str | None = None
    retries: int = DEFAULT_RETRIES

    @property
    def kind(self) -> str:
        return "dask" if self.scheduler else "local"


class ExecutorError(HelmError):
    """The executor cannot start: a bad scheduler address, no cluster there, a missing extra."""

    kind = "executor"


class Executor(Protocol):
    """Runs ``fn`` over items; ``fn`` and the items must pickle (they may cross processes)."""

    def map_completed(self, fn: Callable[[T], R], items: Sequence[T]) -> Outcomes[R]:
        """Outcomes as tasks finish; closing the iterator cancels the tasks not yet finished."""
        ...

    def map_ordered(self, fn: Callable[[T], R], items: Sequence[T]) -> Outcomes[R]:
        """The same outcomes in input order, each as soon as it and all before it are done."""
        ...

    def check_files(self, paths: Sequence[str]) -> None:
        """Raise ExecutorError when a worker cannot read one of ``paths`` (tasks read by path)."""
        ...

    def close(self) -> None:
        """Stop workers this executor started (never a cluster it only connected to)."""
        ...

    def __enter__(self) -> Executor: ...

    def __exit__(self, *exc: object) -> None: ...


class Reorder(Generic[R]):
    """Holds outcomes that finished early until every outcome before them has come.

    On an interrupt, ``held`` gives the finished outcomes still waiting for an earlier one, so a
    caller can keep them (in input order, with a gap) instead of losing finished work.
    """

    def __init__(self) -> None:
        self._next = 0
        self._held: dict[int, Outcome[R]] = {}

    def push(self, outcome: Outcome[R]) -> list[Outcome[R]]:
        """Add one outcome; return those now ready, in input order."""
        self._held[outcome.index] = outcome
        ready = []
        while self._next in self._held:
            ready.append(self._held.pop(self._next))
            self._next += 1
        return ready

    def held(self) -> list[Outcome[R]]:
        return [self._held[i] for i in sorted(self._held)]


def in_order(outcomes: Iterable[Outcome[R]]) -> Outcomes[R]:
    reorder: Reorder[R] = Reorder()
    for outcome in outcomes:
        yield from reorder.push(outcome)


class ExecutorBase:
    """``map_ordered`` and the context manager, from a subclass's ``map_completed``."""

    def map_completed(self, fn: Callable[[T], R], items: Sequence[T]) -> Outcomes[R]:
        raise NotImplementedError

    def map_ordered(self, fn: Callable[[T], R], items: Sequence[T]) -> Outcomes[R]:
        return in_order(self.map_completed(fn, items))

    def check_files(self, paths: Sequence[str]) -> None:
        """Local workers share this process's file system: a missing file is that line's error."""

    def close(self) -> None:
        pass

    def __enter__(self) -> ExecutorBase:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def describe(error: BaseException) -> str:
    """One line for a task's exception: its type and message, which is what a user can act on."""
    text = str(error).strip().splitlines()
    return f"{type(error).__name__}: {text[0]}" if text else type(error).__name__
