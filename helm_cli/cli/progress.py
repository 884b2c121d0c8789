"""The progress line on stderr: what is being done, elapsed time, checks so far, best cost.

Shown on a terminal only (stdout, and ``--json`` documents, are never touched), from loading on,
and only once the work has taken ``delay`` seconds, so quick commands never flicker. It erases
itself when the work ends. A search reports its checks and best cost through the
:class:`ExplanationProblem` it is given with :meth:`ProgressLine.watch`.
"""

from __future__ import annotations

import sys
import threading
import time
from types import TracebackType
from typing import Any, Protocol

from helm_cli.render import number


class Watched(Protocol):
    """What the line reads from a running search (an ``ExplanationProblem``)."""

    @property
    def checks(self) -> int: ...

    best_cost: float | None


class ProgressLine:
    """``with ProgressLine() as progress: progress.phase("loading ...")``; rich is imported only
    when the line is actually shown (a terminal, and the work took ``delay`` seconds)."""

    def __init__(self, enabled: bool | None = None, delay: float = 1.0) -> None:
        self.enabled = _stderr_is_terminal() if enabled is None else enabled
        self.delay = delay
        self.started = time.monotonic()
        self.phase_text = "starting"
        self.watched: Watched | None = None
        self.stopping = False
        self._live: Any = None
        self._spinner: Any = None
        self._timer: threading.Timer | None = None
        self._lock = threading.Lock()

    # what the commands call ------------------------------------------------------------
    def phase(self, text: str) -> None:
        self.phase_text = text

    def watch(self, problem: Watched) -> None:
        self.watched = problem

    def stop_requested(self) -> None:
        self.stopping = True

    # rendering -----------------------------------------------------------------------------
    def line(self) -> str:
        parts = [self.phase_text, f"{time.monotonic() - self.started:.1f} s"]
        watched = self.watched
        if watched is not None:
            parts.append(f"{watched.checks:,} checks")
            best = watched.best_cost
            parts.append("no explanation yet" if best is None else f"best cost {number(best)}")
            parts.append(
                "stopping: keeping the best so far (Ctrl-C again quits)"
                if self.stopping
                else "Ctrl-C stops and keeps the best so far"
            )
        return " · ".join(parts)

    def _render(self) -> Any:
        self._spinner.update(text=self.line())
        return self._spinner

    def _start(self) -> None:
        from rich.live import Live
        from rich.spinner import Spinner

        from helm_cli.cli.common import stderr

        with self._lock:
            if self._timer is None:  # already closed
                return
            self._spinner = Spinner("dots")
            self._live = Live(
                get_renderable=self._render,
                console=stderr(),
                transient=True,
                refresh_per_second=4,
            )
            self._live.start()

    def __enter__(self) -> ProgressLine:
        if self.enabled:
            self._timer = threading.Timer(self.delay, self._start)
            self._timer.daemon = True
            self._timer.start()
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        error: BaseException | None,
        trace: TracebackType | None,
    ) -> None:
        with self._lock:
            if self._timer is not None:
                self._timer.cancel()
                self._timer = None
            if self._live is not None:
                self._live.stop()
                self._live = None


def _stderr_is_terminal() -> bool:
    try:
        return sys.stderr.isatty()
    except (AttributeError, ValueError):
        return False
