"""The seam between the runner and whatever runs its work: results always in input order.

A plain process pool until the project's executor layer (``helm_cli.executors``, local pool or
Dask) is available; ``run_ordered`` is the only place that knows.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from typing import TypeVar

T = TypeVar("T")
R = TypeVar("R")


def run_ordered(
    work: Callable[[T], R],
    items: Sequence[T],
    jobs: int,
    done: Callable[[int, R], None] | None = None,
) -> list[R]:
    """``[work(x) for x in items]``, in ``jobs`` processes; ``done(i, result)`` as each finishes."""
    results: dict[int, R] = {}
    if jobs <= 1:
        for i, item in enumerate(items):
            results[i] = work(item)
            if done is not None:
                done(i, results[i])
    else:
        with ProcessPoolExecutor(max_workers=jobs) as pool:
            futures = {pool.submit(work, item): i for i, item in enumerate(items)}
            for future in as_completed(futures):
                i = futures[future]
                results[i] = future.result()
                if done is not None:
                    done(i, results[i])
    return [results[i] for i in range(len(items))]
