"""Running helm-cli in a real process, as a user's shell does: exit codes, stderr, signals.

``run`` pipes stdout and stderr; ``Terminal`` gives the process a pseudo-terminal as stderr (the
progress line shows only on a terminal) while stdout stays a pipe, and waits for text to appear
there before a test sends a signal, so no test depends on timing.
"""

from __future__ import annotations

import os
import pty
import select
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

from tests.conftest import default_sigint

REPO = Path(__file__).resolve().parent.parent
STDERR_LIMIT = 2_500  # bytes: one error line and one hint, however large the input
WAIT = 120.0  # seconds a test waits for something to appear before it gives up (not a target)


def run(*args: object, cwd: Path = REPO) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "helm_cli", *map(str, args)],
        capture_output=True,
        text=True,
        cwd=cwd,
        timeout=300,
        check=False,
    )


def check_error(
    result: subprocess.CompletedProcess[str], starts: str = "", needle: str = ""
) -> tuple[str, str]:
    """Exit 2, nothing on stdout, exactly ``error: ...`` and ``  hint: ...``, bounded, no
    traceback; returns the two lines."""
    assert result.returncode == 2, (result.returncode, result.stdout, result.stderr)
    assert result.stdout == ""
    assert "Traceback" not in result.stderr
    assert len(result.stderr.encode()) < STDERR_LIMIT, len(result.stderr)
    lines = result.stderr.splitlines()
    assert len(lines) == 2, result.stderr
    error, hint = lines
    assert error.startswith("error: " + starts), error
    assert hint.startswith("  hint: ") and len(hint) > len("  hint: "), hint
    assert needle in result.stderr, result.stderr
    for click_format in ("Usage:", "Error:", "Try '"):
        assert click_format not in result.stderr
    return error, hint


class Terminal:
    """helm-cli with a pseudo-terminal as stderr (wide, so the progress line is not cut)."""

    def __init__(self, *args: object, stdin: int | None = None) -> None:
        self.master, slave = pty.openpty()
        env = {**os.environ, "COLUMNS": "250", "TERM": "xterm"}
        self.process = subprocess.Popen(
            [sys.executable, "-m", "helm_cli", *map(str, args)],
            stdout=subprocess.PIPE,
            stderr=slave,
            stdin=stdin if stdin is not None else subprocess.DEVNULL,
            cwd=REPO,
            env=env,
            preexec_fn=default_sigint,  # a background `make test` would pass SIGINT ignored
        )
        os.close(slave)
        self.seen = b""

    def wait_for(self, *texts: str) -> str:
        """Read the terminal until every text has appeared (or the process ended)."""
        deadline = time.monotonic() + WAIT
        while time.monotonic() < deadline:
            decoded = self.seen.decode(errors="replace")
            if all(t in decoded for t in texts):
                return decoded
            if not self._read(0.2) and self.process.poll() is not None:
                break
        raise AssertionError(f"never saw {texts!r} on the terminal: {self.seen[-2000:]!r}")

    def _read(self, timeout: float) -> bool:
        ready, _, _ = select.select([self.master], [], [], timeout)
        if not ready:
            return False
        try:
            chunk = os.read(self.master, 65536)
        except OSError:  # the process closed the terminal
            return False
        self.seen += chunk
        return bool(chunk)

    def interrupt(self) -> None:
        self.process.send_signal(signal.SIGINT)

    def finish(self) -> tuple[int, str, str]:
        """Exit code, stdout, and everything the terminal showed (both drained as they come, so
        that neither fills up and blocks the process)."""
        assert self.process.stdout is not None
        chunks: list[bytes] = []
        reader = threading.Thread(target=lambda: chunks.append(self.process.stdout.read()))  # type: ignore[union-attr]
        reader.start()
        deadline = time.monotonic() + WAIT
        while self.process.poll() is None and time.monotonic() < deadline:
            self._read(0.1)
        code = self.process.wait(timeout=WAIT)
        reader.join(WAIT)
        while self._read(0.1):
            pass
        os.close(self.master)
        return code, b"".join(chunks).decode(), self.seen.decode(errors="replace")

    def kill(self) -> None:
        if self.process.poll() is None:
            self.process.kill()
            self.process.wait()
