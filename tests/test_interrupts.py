"""Ctrl-C in a real process at several moments: while loading (exit 130, ``interrupted``, no
traceback, never click's ``Aborted!``), and during a search (the best explanation so far, exit 3:
for ``blind`` and ``astar`` that is greedy's explanation, and the message suggests ``ihs``).

The loading moment is made certain with a named pipe as the domain file: once the test has opened
the pipe's writing end, the process is inside ``read_text`` waiting for data. The search moment is
certain once the progress line (stderr on a pseudo-terminal) shows a best cost, which only the
search sets.
"""

from __future__ import annotations

import errno
import json
import os
import re
import time
from pathlib import Path

import pytest

from tests.cli_process import WAIT, Terminal, default_sigint, run

REPO = Path(__file__).resolve().parent.parent
DEMO_PROBLEM = REPO / "problems" / "rover-battery.pddl"
DEMO_FOIL = REPO / "foils" / "rover-battery-direct.plan"
N = 22  # predicates q1..qN: blind and astar would need minutes, greedy needs milliseconds


def release(writer: int) -> None:
    """Close the pipe a moment after the signal. A SIGINT that lands between the process's
    open() and its read() only sets Python's flag, and the read then blocks until the pipe
    closes; Python acts on the flag as soon as read() returns, so the Ctrl-C is still handled
    while loading (one that lands during the read interrupts it at once)."""
    time.sleep(0.2)
    os.close(writer)


def open_writer(fifo: Path) -> int:
    """Open the pipe's writing end once the process has opened it for reading: from then on
    the process is blocked reading the file, i.e. loading."""
    deadline = time.monotonic() + WAIT
    while time.monotonic() < deadline:
        try:
            return os.open(fifo, os.O_WRONLY | os.O_NONBLOCK)
        except OSError as exc:
            if exc.errno != errno.ENXIO:  # ENXIO: no reader yet
                raise
            time.sleep(0.05)
    raise AssertionError("the process never opened the domain file")


COMMANDS = {
    "validate": ["validate", "{domain}", DEMO_PROBLEM, DEMO_FOIL],
    "lattice": ["lattice", "{domain}", DEMO_PROBLEM, DEMO_FOIL],
    "explain": ["explain", "{domain}", DEMO_PROBLEM, DEMO_FOIL, "--json"],
    "abstract": ["abstract", "{domain}", DEMO_PROBLEM, "--node", "full_store", "--out", "{out}"],
}


@pytest.mark.parametrize("command", list(COMMANDS))
def test_ctrl_c_while_loading_exits_130(tmp_path: Path, command: str) -> None:
    fifo = tmp_path / "domain.pddl"
    os.mkfifo(fifo)
    args = [str(a).format(domain=fifo, out=tmp_path / "out") for a in COMMANDS[command]]
    terminal = Terminal(*args)
    try:
        writer = open_writer(fifo)
        os.write(writer, b"(define (domain rover-battery)\n")  # half a file: still loading
        terminal.wait_for("loading")  # the progress line, on a terminal, from loading on
        terminal.interrupt()
        release(writer)
        code, out, shown = terminal.finish()
    finally:
        terminal.kill()
    assert code == 130, shown
    assert out == ""
    assert shown.rstrip().endswith("interrupted"), shown
    assert "Traceback" not in shown
    assert "Aborted" not in shown


def test_ctrl_c_while_loading_without_a_terminal(tmp_path: Path) -> None:
    """No pseudo-terminal: plain pipes, as in a CI job; nothing but ``interrupted`` on stderr."""
    import subprocess
    import sys

    fifo = tmp_path / "domain.pddl"
    os.mkfifo(fifo)
    process = subprocess.Popen(
        [sys.executable, "-m", "helm_cli", "explain", fifo, DEMO_PROBLEM, DEMO_FOIL],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        cwd=REPO,
        preexec_fn=default_sigint,  # a background `make test` would pass SIGINT ignored
    )
    try:
        writer = open_writer(fifo)
        process.send_signal(2)
        release(writer)
        out, err = process.communicate(timeout=WAIT)
    finally:
        if process.poll() is None:
            process.kill()
    assert process.returncode == 130, err
    assert out == b""
    assert err.decode().strip() == "interrupted"


def slow_instance(folder: Path) -> tuple[Path, Path, list[Path], str]:
    """Two foils: one refuted by {r} (cost 7) or {s, t, u} (2 + 2 + 2), the other only by all
    of q1..qN (2 each). Optimum {s, t, u, q1..qN}; greedy takes r first (the only single
    predicate that refutes anything; no pair does, so its §5 pair lookahead finds nothing) and
    returns {r, q1..qN}; every relevant predicate costs 6 more."""
    qs = [f"q{i}" for i in range(1, N + 1)]
    actions = [
        "(:action set-r :parameters () :precondition (ready) :effect (r))",
        "(:action clear-r :parameters () :precondition (r) :effect (not (r)))",
        "(:action drop-r :parameters () :precondition (ready) :effect (not (r)))",
        "(:action prepare :parameters () :precondition (ready) :effect (and (s) (t) (u)))",
        "(:action open-a :parameters () :precondition (and (r) (s)) :effect (g))",
        "(:action open-b :parameters () :precondition (and (r) (t)) :effect (g))",
        "(:action open-c :parameters () :precondition (and (r) (u)) :effect (g))",
        "(:action make-g :parameters () :precondition (and) :effect (g))",
        "(:action make-h :parameters () :precondition (and) :effect (h))",
    ]
    for q in qs:
        actions.append(f"(:action set-{q} :parameters () :precondition (ready) :effect ({q}))")
        actions.append(f"(:action use-{q} :parameters () :precondition ({q}) :effect (h))")
    predicates = " ".join(f"({p})" for p in ["r", "s", "t", "u", "g", "h", "ready", *qs])
    domain = folder / "slow-domain.pddl"
    domain.write_text(
        f"(define (domain slow)\n (:requirements :strips)\n (:predicates {predicates})\n "
        + "\n ".join(actions)
        + ")\n",
        encoding="utf-8",
    )
    problem = folder / "slow-problem.pddl"
    problem.write_text(
        "(define (problem slow-1) (:domain slow) (:init (ready)) (:goal (and (g) (h))))\n",
        encoding="utf-8",
    )
    gates = folder / "gates.plan"
    gates.write_text("(open-a)\n(open-b)\n(open-c)\n(make-h)\n", encoding="utf-8")
    counter = folder / "counter.plan"
    counter.write_text("(make-g)\n" + "".join(f"(use-{q})\n" for q in qs), encoding="utf-8")
    return domain, problem, [gates, counter], ",".join(["r", "s", "t", "u", *qs])


@pytest.mark.parametrize("method", ["blind", "astar"])
def test_ctrl_c_during_search_returns_greedys_explanation(tmp_path: Path, method: str) -> None:
    domain, problem, foils, predicates = slow_instance(tmp_path)
    terminal = Terminal(
        "explain", domain, problem, *foils, "--abstract", predicates, "--method", method, "--json"
    )
    try:
        shown = terminal.wait_for("best cost", "checks")
        terminal.interrupt()
        code, out, shown = terminal.finish()
    finally:
        terminal.kill()
    assert code == 3, shown
    assert "Traceback" not in shown
    # the progress line: what is done, elapsed time, checks so far, best cost found
    line = re.search(r"searching \(\w+\) · \d+\.\d s · [\d,]+ checks · best cost (\d+)", shown)
    assert line is not None, shown
    assert int(line[1]) == 7 + 2 * N  # greedy's, found before the search proper started
    doc = json.loads(out)  # stdout holds the JSON document only, progress went to the terminal
    assert doc["stopped"] is True and doc["optimal"] is False
    [best] = doc["explanations"]
    assert best["predicates"] == ["r", *(f"q{i}" for i in range(1, N + 1))]  # greedy's
    assert best["cost"] == 7 + 2 * N  # the optimum is 6 + 2N; every relevant predicate 13 + 2N
    assert "greedy's explanation" in doc["message"]
    assert "--method ihs" in doc["message"]
    assert all(f["verdict"] == "invalid" for f in best["foils"])


def test_same_instance_is_solved_by_ihs_and_greedy_gives_the_incumbent() -> None:
    """The two figures the interrupt test relies on, computed to the end."""
    import tempfile

    with tempfile.TemporaryDirectory() as folder:
        domain, problem, foils, predicates = slow_instance(Path(folder))
        for method, cost, optimal in (("ihs", 6 + 2 * N, True), ("greedy", 7 + 2 * N, False)):
            result = run(
                "explain",
                domain,
                problem,
                *foils,
                "--abstract",
                predicates,
                "--method",
                method,
                "--json",
            )
            assert result.returncode == 0, result.stderr
            doc = json.loads(result.stdout)
            assert doc["explanations"][0]["cost"] == cost
            assert doc["optimal"] is optimal
