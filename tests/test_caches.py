"""The grammar cache (`loading/grammar_cache.py`) and the task cache (`loading/task_cache.py`).

Both must be safe with processes starting at once on an empty cache, never trust a corrupt or
stale file (rebuild it instead), survive folders they cannot write, and give exactly what an
uncached load gives.
"""

from __future__ import annotations

import hashlib
import os
import pickle
import subprocess
import sys
from dataclasses import fields
from pathlib import Path

import pytest
from conftest import REPO, ipc_problem_path, require_benchmarks
from pddl.parser.domain import DomainParser
from pddl.parser.problem import ProblemParser

from helm_cli.errors import HelmError
from helm_cli.loading import grammar_cache, task_cache
from helm_cli.loading.load import _load_task, load_task
from helm_cli.loading.parse import parse_domain_text
from helm_cli.loading.task import Task

DOMAIN = REPO / "domains" / "rover-battery.pddl"
PROBLEM = REPO / "problems" / "rover-battery.pddl"
PLAN = REPO / "plans" / "rover-battery.plan"
KINDS = (DomainParser, ProblemParser)


@pytest.fixture
def cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    folder = tmp_path / "cache"
    monkeypatch.setenv("HELM_CLI_CACHE_DIR", str(folder))
    monkeypatch.delenv("HELM_CLI_TASK_CACHE", raising=False)
    return folder


def build(kind: type = DomainParser) -> object:
    return grammar_cache.build_lark(kind.start_symbol, kind.transformer_cls())  # type: ignore[attr-defined]


def loaded_from_cache(parser: object) -> bool:
    return getattr(parser, "source_path", None) == "<deserialized>"


def contents(task: Task) -> tuple[object, ...]:
    """A task's value: Domain, Problem and Task compare by identity (``eq=False``)."""
    return tuple(
        getattr(part, f.name) for part in (task.domain, task.problem) for f in fields(part)
    )


def grammar_files(folder: Path) -> list[Path]:
    return sorted(folder.glob(f"pddl-*{grammar_cache.SUFFIX}"))


def parses_the_domain(parser: object) -> bool:
    domain = parser.parse(DOMAIN.read_text().lower())  # type: ignore[attr-defined]
    return str(domain.name) == "rover-battery"


# grammar cache ----------------------------------------------------------------------------


def test_first_build_writes_the_cache_and_the_next_reads_it(cache: Path) -> None:
    first = build()
    assert not loaded_from_cache(first)
    [path] = grammar_files(cache)
    second = build()
    assert loaded_from_cache(second)
    assert parses_the_domain(first) and parses_the_domain(second)
    assert not list(cache.glob(".*.tmp"))  # the temporary file was moved, not left behind
    assert path.name.startswith("pddl-domain-")


def test_cached_and_uncached_parsers_give_the_same_task(
    cache: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("HELM_CLI_TASK_CACHE", "0")
    monkeypatch.setenv("HELM_CLI_CACHE_DIR", "")  # no grammar cache at all
    _reset_parsers(monkeypatch)
    uncached = load_task(DOMAIN, PROBLEM)
    monkeypatch.setenv("HELM_CLI_CACHE_DIR", str(cache))
    for _ in range(2):  # the build that writes the cache, then a parser read from it
        _reset_parsers(monkeypatch)
        assert contents(load_task(DOMAIN, PROBLEM)) == contents(uncached)
    assert len(grammar_files(cache)) == 2


def _reset_parsers(monkeypatch: pytest.MonkeyPatch) -> None:
    from helm_cli.loading import parse

    monkeypatch.setattr(parse, "_PARSERS", {})


def _corrupt(path: Path, how: str) -> None:
    data = path.read_bytes()
    corrupted = {
        "truncated": data[: len(data) // 2],
        "empty": b"",
        "garbage": os.urandom(len(data)),
        "trailing bytes": data + b"\x80junk",
        "wrong header": b"0" * 64 + data[64:],
        "bad pickle": data.split(b"\n", 1)[0] + b"\n" + b"not a pickle at all",
    }[how]
    path.write_bytes(corrupted)


@pytest.mark.parametrize(
    "how", ["truncated", "empty", "garbage", "trailing bytes", "wrong header", "bad pickle"]
)
def test_a_corrupt_cache_is_rebuilt_not_trusted(cache: Path, how: str) -> None:
    build()
    [path] = grammar_files(cache)
    good = path.read_bytes()
    _corrupt(path, how)
    assert not grammar_cache.intact(path, good.split(b"\n", 1)[0])
    rebuilt = build()
    assert not loaded_from_cache(rebuilt)  # built from the grammar, not from the bad file
    assert parses_the_domain(rebuilt)
    assert grammar_cache.intact(path, good.split(b"\n", 1)[0])  # replaced by a whole file
    assert loaded_from_cache(build())


def test_a_stale_cache_for_another_grammar_is_rebuilt(cache: Path) -> None:
    """A whole, valid lark cache file, but made for other options: lark's header differs."""
    from lark import Lark

    build()
    [path] = grammar_files(cache)
    expected = path.read_bytes().split(b"\n", 1)[0]
    path.unlink()
    Lark('start: "a"', parser="lalr", cache=str(path))  # lark writes its own file there
    assert path.read_bytes().split(b"\n", 1)[0] != expected
    rebuilt = build()
    assert not loaded_from_cache(rebuilt) and parses_the_domain(rebuilt)
    assert path.read_bytes().split(b"\n", 1)[0] == expected


@pytest.mark.parametrize("package", ["pddl", "lark"])
def test_another_version_uses_another_file(
    cache: Path, monkeypatch: pytest.MonkeyPatch, package: str
) -> None:
    build()
    [old] = grammar_files(cache)
    module = __import__(package)
    monkeypatch.setattr(module, "__version__", "99.0.0")
    rebuilt = build()
    assert not loaded_from_cache(rebuilt)
    names = {p.name for p in grammar_files(cache)}
    assert old.name in names and len(names) == 2


def test_another_grammar_text_uses_another_file() -> None:
    grammar = "start: NAME\n%import common.CNAME -> NAME\n"
    assert grammar_cache.file_name(grammar, "domain") != grammar_cache.file_name(
        grammar + " ", "domain"
    )
    assert grammar_cache.file_name(grammar, "domain") != grammar_cache.file_name(grammar, "problem")


def test_an_unwritable_location_falls_back_to_the_next(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # a folder below a regular file can be neither created nor written, even by root
    blocker = tmp_path / "read-only-install"
    blocker.write_text("not a folder")
    user = tmp_path / "xdg"
    monkeypatch.setattr(grammar_cache, "cache_locations", lambda: [blocker / "cache", user])
    assert not loaded_from_cache(build())
    assert len(grammar_files(user)) == 1
    assert loaded_from_cache(build())


def test_nothing_writable_means_no_cache_and_still_works(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("")
    monkeypatch.setattr(grammar_cache, "cache_locations", lambda: [blocker / "a", blocker / "b"])
    for _ in range(2):
        parser = build()
        assert not loaded_from_cache(parser) and parses_the_domain(parser)
    assert not list(tmp_path.rglob("pddl-*"))


def test_a_read_only_location_with_a_cache_is_read(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A cache made at install time in a folder nobody may write any more is still used."""
    install = tmp_path / "install"
    monkeypatch.setattr(grammar_cache, "cache_locations", lambda: [install])
    build()
    blocker = tmp_path / "blocked"
    blocker.write_text("")
    monkeypatch.setattr(grammar_cache, "cache_locations", lambda: [install, blocker / "user"])
    monkeypatch.setattr(grammar_cache, "_writable", lambda folder: False)
    assert loaded_from_cache(build())


def test_default_locations(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    monkeypatch.delenv("HELM_CLI_CACHE_DIR", raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    install, user = grammar_cache.cache_locations()
    assert install == Path(grammar_cache.__file__).parent / "__pycache__"
    assert user == tmp_path / "helm-cli"
    monkeypatch.setenv("HELM_CLI_CACHE_DIR", "")
    assert grammar_cache.cache_locations() == []


def _validate_process(cache: Path) -> subprocess.Popen[str]:
    env = {**os.environ, "HELM_CLI_CACHE_DIR": str(cache)}
    env.pop("HELM_CLI_TASK_CACHE", None)
    argv = [sys.executable, "-m", "helm_cli", "validate", str(DOMAIN), str(PROBLEM), str(PLAN)]
    return subprocess.Popen(
        argv, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=REPO
    )


@pytest.mark.parametrize("attempt", range(3))
def test_processes_starting_at_once_with_an_empty_cache_all_succeed(
    tmp_path: Path, attempt: int
) -> None:
    cache = tmp_path / "empty-cache"
    processes = [_validate_process(cache) for _ in range(2 + attempt)]
    for process in processes:
        out, err = process.communicate(timeout=120)
        assert process.returncode == 0, err
        assert out == f"{PLAN}: valid under noop semantics (5 steps, cost 5)\n"
        assert err == ""
    files = grammar_files(cache)
    assert len(files) == 2  # one per grammar start symbol, whichever process won
    assert not list(cache.glob(".*.tmp"))
    check = (
        "from pddl.parser.domain import DomainParser as D\n"
        "from pddl.parser.problem import ProblemParser as P\n"
        "from helm_cli.loading.parse import _parser\n"
        "print(_parser(D).source_path, _parser(P).source_path)\n"
    )
    env = {**os.environ, "HELM_CLI_CACHE_DIR": str(cache)}
    result = subprocess.run(
        [sys.executable, "-c", check], env=env, capture_output=True, text=True, check=True
    )
    assert result.stdout.split() == ["<deserialized>", "<deserialized>"]


def test_a_failed_parse_still_restores_tracebacklimit_with_a_cached_parser(cache: Path) -> None:
    build()
    had = hasattr(sys, "tracebacklimit")
    with pytest.raises(HelmError):
        parse_domain_text("(define (domain x) (:predicates (p)) ))", "bad.pddl")
    assert hasattr(sys, "tracebacklimit") == had


def test_golden_output_with_a_warm_task_cache(ipc: Path, tmp_path: Path, cache: Path) -> None:
    """Every golden file, byte for byte, with each task loaded once and then from the cache."""
    from golden.regenerate import CASES, golden_path, golden_text, run_case

    for case in CASES:
        expected = golden_path(case).read_text(encoding="utf-8")
        for attempt in ("cold", "warm"):
            folder = tmp_path / case.name / attempt
            folder.mkdir(parents=True)
            assert golden_text(*run_case(case, ipc, folder)) == expected, (case.name, attempt)
    assert len(list(cache.glob("task-*.pickle"))) == len({(c.domain, c.problem) for c in CASES})


# task cache -------------------------------------------------------------------------------


def test_a_cached_task_equals_a_freshly_loaded_one(cache: Path) -> None:
    fresh = _load_task(DOMAIN, PROBLEM, False)
    first = load_task(DOMAIN, PROBLEM)  # loads and stores
    [entry] = cache.glob("task-*.pickle")
    second = load_task(DOMAIN, PROBLEM)  # from the cache
    assert contents(fresh) == contents(first) == contents(second)
    assert second is not first
    assert entry.is_file()


@pytest.mark.parametrize(
    ("domain", "problem"),
    [("rovers", "p01"), ("barman", "pfile01-001"), ("woodworking", "p01"), ("sokoban", "p01")],
)
def test_cached_ipc_tasks_equal_fresh_ones(cache: Path, domain: str, problem: str) -> None:
    paths = ipc_problem_path(require_benchmarks(), domain, problem)
    fresh = _load_task(*paths, False)
    load_task(*paths)
    cached = task_cache.get(_key(*paths))
    assert cached is not None and contents(cached) == contents(fresh)
    assert contents(load_task(*paths)) == contents(fresh)


def _key(domain: Path, problem: Path, fond: bool = False) -> str:
    return task_cache.key(str(domain), domain.read_text(), str(problem), problem.read_text(), fond)


@pytest.mark.parametrize("how", ["truncated", "garbage", "empty", "other key", "not a task"])
def test_a_corrupt_task_entry_is_ignored_and_replaced(cache: Path, how: str) -> None:
    expected = load_task(DOMAIN, PROBLEM)
    [entry] = cache.glob("task-*.pickle")
    data = entry.read_bytes()
    magic, key, _ = data.split(b"\n", 2)
    if how == "truncated":
        entry.write_bytes(data[: len(data) // 2])
    elif how == "garbage":
        entry.write_bytes(os.urandom(len(data)))
    elif how == "empty":
        entry.write_bytes(b"")
    elif how == "other key":
        entry.write_bytes(magic + b"\n" + b"f" * len(key) + b"\n" + data.split(b"\n", 2)[2])
    else:
        entry.write_bytes(magic + b"\n" + key + b"\n" + pickle.dumps({"not": "a task"}))
    assert task_cache.get(_key(DOMAIN, PROBLEM)) is None
    assert contents(load_task(DOMAIN, PROBLEM)) == contents(expected)
    rewritten = task_cache.get(_key(DOMAIN, PROBLEM))  # rewritten whole
    assert rewritten is not None and contents(rewritten) == contents(expected)


def test_an_edited_file_is_never_served_from_the_cache(cache: Path, tmp_path: Path) -> None:
    domain, problem = tmp_path / "domain.pddl", tmp_path / "problem.pddl"
    domain.write_text(DOMAIN.read_text())
    problem.write_text(PROBLEM.read_text())
    before = load_task(domain, problem)
    assert contents(load_task(domain, problem)) == contents(before)
    text = problem.read_text()
    goal = "(:goal (communicated_rock_data w1))"
    assert goal in text
    problem.write_text(text.replace(goal, "(:goal (communicated_rock_data w0))"))
    after = load_task(domain, problem)
    assert contents(after) == contents(_load_task(domain, problem, False))
    assert contents(after) != contents(before)
    assert len(list(cache.glob("task-*.pickle"))) == 2


def test_the_key_covers_paths_flag_contents_and_loader_source(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    base = ("d.pddl", "(define)", "p.pddl", "(define)", False)
    keys = {
        task_cache.key(*base),
        task_cache.key("other.pddl", *base[1:]),
        task_cache.key(*base[:2], "other.pddl", *base[3:]),
        task_cache.key(base[0], "(define )", *base[2:]),
        task_cache.key(*base[:3], "(define )", False),
        task_cache.key(*base[:4], True),
    }
    assert len(keys) == 6
    monkeypatch.setattr(task_cache, "_code_digest", lambda: b"another loader")
    assert task_cache.key(*base) not in keys


def test_bad_input_is_not_cached(cache: Path, tmp_path: Path) -> None:
    broken = tmp_path / "broken.pddl"
    broken.write_text(PROBLEM.read_text().replace("(:goal", "(:goal (unknown-predicate)", 1))
    for _ in range(2):
        with pytest.raises(HelmError):
            load_task(DOMAIN, broken)
    assert not list(cache.glob("task-*.pickle"))


def test_the_task_cache_can_be_turned_off(cache: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("HELM_CLI_TASK_CACHE", "0")
    load_task(DOMAIN, PROBLEM)
    assert not list(cache.glob("task-*.pickle"))


def test_an_unwritable_task_cache_is_no_cache(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("")
    monkeypatch.setenv("HELM_CLI_CACHE_DIR", str(blocker / "cache"))
    assert contents(load_task(DOMAIN, PROBLEM)) == contents(_load_task(DOMAIN, PROBLEM, False))


def test_old_entries_are_pruned(cache: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(task_cache, "MAX_ENTRIES", 3)
    task = load_task(DOMAIN, PROBLEM)
    for i in range(6):
        task_cache.put(hashlib.sha256(str(i).encode()).hexdigest(), task)
    assert len(list(cache.glob("task-*.pickle"))) == 3


# warnings and ADL parsers through the caches ---------------------------------------------------

ERRORS = REPO / "tests" / "errors"
WARNED = (ERRORS / "domain-unsupported-forall.pddl", ERRORS / "base-problem.pddl")


def test_a_cached_task_warns_as_the_fresh_load_did(
    cache: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from helm_cli.errors import PDDLWarning
    from helm_cli.loading import load

    with pytest.warns(PDDLWarning) as fresh:
        first = load_task(*WARNED)
    assert first.warnings and len(list(cache.glob("task-*.pickle"))) == 1

    def not_loaded(*_: object) -> Task:
        raise AssertionError("the task was loaded again, not read from the cache")

    monkeypatch.setattr(load, "_load_task", not_loaded)
    with pytest.warns(PDDLWarning) as cached:
        second = load_task(*WARNED)
    assert second.warnings == first.warnings
    assert [str(w.message) for w in cached] == [str(w.message) for w in fresh]
    assert ":universal-preconditions" in str(cached[0].message)


def test_a_real_process_prints_the_warnings_on_a_cache_hit_too(cache: Path) -> None:
    env = {**os.environ, "HELM_CLI_CACHE_DIR": str(cache)}
    env.pop("HELM_CLI_TASK_CACHE", None)
    plan = ERRORS / "base.plan"
    argv = [sys.executable, "-m", "helm_cli", "validate", *map(str, WARNED), str(plan)]
    runs = [subprocess.run(argv, env=env, capture_output=True, text=True, cwd=REPO) for _ in "ab"]
    assert len(list(cache.glob("task-*.pickle"))) == 1  # the second run was a hit
    first, second = runs
    assert first.returncode == second.returncode and first.returncode in (0, 1)
    assert first.stderr.startswith(f"warning: {WARNED[0]}:32:24: "), first.stderr
    assert second.stderr == first.stderr and second.stdout == first.stdout
    as_json = subprocess.run([*argv, "--json"], env=env, capture_output=True, text=True, cwd=REPO)
    assert "warning" not in as_json.stdout and as_json.stderr == first.stderr


def test_the_cached_grammar_serves_the_adl_parsers(cache: Path) -> None:
    """The subclassed transformers are bound to a parser read from the cache: an action without
    a precondition and a quantified goal parse, as they would not with `pddl`'s own."""
    from helm_cli.loading import parse

    domain = (
        "(define (domain d) (:requirements :strips :typing :universal-preconditions)"
        " (:types t) (:predicates (p ?x - t)) (:action a :parameters (?x - t) :effect (p ?x)))"
    )
    problem = (
        "(define (problem q) (:domain d) (:requirements :universal-preconditions)"
        " (:objects o - t) (:init) (:goal (forall (?x - t) (p ?x))))"
    )
    for attempt in ("build", "read"):
        parse._PARSERS.clear()
        parsed = parse.parse_domain_text(domain, "d.pddl")
        assert [str(a.name) for a in parsed.actions] == ["a"], attempt
        assert parse.parse_problem_text(problem, "q.pddl") is not None, attempt
        parsers = parse._PARSERS.values()
        assert all(loaded_from_cache(p) for p in parsers) == (attempt == "read")
    assert len(grammar_files(cache)) == 2
    parse._PARSERS.clear()
