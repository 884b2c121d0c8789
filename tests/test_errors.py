"""The error corpus: every broken input gives one located ``error:`` line, exit 2, no traceback.

Each file in ``tests/errors/`` breaks one thing; most break one place of the valid
``base-domain.pddl``/``base-problem.pddl`` task (run with ``base.plan``). A case names the files
to pass, the file the error must point into, a substring of the message and the exact
``LINE:COL`` (``None`` where the source gives no position, e.g. a missing file).
"""

from __future__ import annotations

import json
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest
from click.testing import CliRunner

from helm_cli.cli.main import cli
from helm_cli.loading.load import load_task

REPO = Path(__file__).resolve().parent.parent
ERRORS = REPO / "tests" / "errors"
BASE_DOMAIN = "base-domain.pddl"
BASE_PROBLEM = "base-problem.pddl"
BASE_PLAN = "base.plan"
IPC_DOMAINS = ("barman", "rovers", "satellite", "sokoban", "woodworking")
_MISSING = object()


@dataclass(frozen=True)
class Case:
    domain: str = BASE_DOMAIN
    problem: str = BASE_PROBLEM
    plans: tuple[str, ...] = (BASE_PLAN,)
    at: str = ""  # the file the error points into; "" means the one broken file
    message: str = ""
    where: str | None = None  # "LINE:COL"

    def files(self) -> list[str]:
        return [self.domain, self.problem, *self.plans]

    def culprit(self) -> str:
        if self.at:
            return self.at
        broken = [f for f in self.files() if not f.startswith("base")]
        assert len(broken) == 1, f"say which file the error is in: {broken}"
        return broken[0]


def domain(name: str, message: str, where: str | None, at: str = "") -> Case:
    return Case(domain=name, message=message, where=where, at=at)


def problem(name: str, message: str, where: str | None, at: str = "") -> Case:
    return Case(problem=name, message=message, where=where, at=at)


def plan(name: str, message: str, where: str | None) -> Case:
    return Case(plans=(name,), message=message, where=where)


CASES: dict[str, Case] = {
    # syntax
    "syntax-unbalanced-parens": domain(
        "domain-syntax-unbalanced-parens.pddl",
        "unexpected '(' (the file has 1 more '(' than ')')",
        "19:37",
    ),
    "syntax-unclosed-at-eof": domain(
        "domain-syntax-unclosed-at-eof.pddl", "'(define' is never closed", "2:1"
    ),
    "syntax-extra-paren": problem(
        "problem-syntax-extra-paren.pddl",
        "unexpected ')' (the file has 1 more ')' than '(')",
        "7:17",
    ),
    "syntax-unexpected-token": domain(
        "domain-syntax-unexpected-token.pddl", "unexpected ':precondtion'", "25:5"
    ),
    "syntax-unknown-requirement": domain(
        "domain-syntax-unknown-requirement.pddl", "unknown requirement ':teleport'", "3:26"
    ),
    "syntax-garbage-top-level": domain(
        "domain-syntax-garbage-top-level.pddl",
        "unexpected '(' after the end of the (define ...) block",
        "35:1",
    ),
    "syntax-not-define": domain(
        "domain-syntax-not-define.pddl",
        "expected '(define (domain NAME) ...)', found '(domain'",
        "2:1",
    ),
    "syntax-problem-as-domain": domain(
        BASE_PROBLEM,
        "found '(define (problem ...)': this is a problem file",
        "2:9",
        at=BASE_PROBLEM,
    ),
    "syntax-domain-as-problem": problem(
        BASE_DOMAIN, "found '(define (domain ...)': this is a domain file", "2:9", at=BASE_DOMAIN
    ),
    "syntax-plan-as-domain": domain(BASE_PLAN, "found '(move'", "2:1", at=BASE_PLAN),
    # undeclared predicates
    "undeclared-predicate-pre": domain(
        "domain-undeclared-predicate-pre.pddl",
        "undeclared predicate 'connected' in action 'move'",
        "19:38",
    ),
    "undeclared-predicate-eff": domain(
        "domain-undeclared-predicate-eff.pddl",
        "undeclared predicate 'visited' in action 'move'",
        "20:50",
    ),
    "undeclared-predicate-init": problem(
        "problem-undeclared-predicate-init.pddl",
        "undeclared predicate 'full' in the initial state",
        "10:5",
    ),
    "undeclared-predicate-goal": problem(
        "problem-undeclared-predicate-goal.pddl",
        "undeclared predicate 'delivered' in the goal",
        "17:15",
    ),
    # arity
    "wrong-arity-domain": domain(
        "domain-wrong-arity.pddl",
        "predicate 'empty' takes 1 argument(s), 2 given in action 'pick'",
        "25:53",
    ),
    "wrong-arity-problem": problem(
        "problem-wrong-arity.pddl",
        "predicate 'linked' takes 2 argument(s), 1 given in the initial state",
        "13:5",
    ),
    # names
    "undeclared-variable": domain(
        "domain-undeclared-variable.pddl", "undeclared variable '?x' in action 'drop'", "31:49"
    ),
    "unknown-constant": domain(
        "domain-unknown-constant.pddl", "unknown constant 'depot' in action 'drop'", "31:31"
    ),
    "unknown-object-init": problem(
        "problem-unknown-object-init.pddl", "unknown object 's2' in the initial state", "11:16"
    ),
    "unknown-object-goal": problem(
        "problem-unknown-object-goal.pddl", "unknown object 'r2' in the goal", "17:31"
    ),
    "unknown-object-function": problem(
        "problem-unknown-object-function.pddl",
        "unknown object 'volcano' in the initial state",
        "15:54",
    ),
    "undeclared-function": problem(
        "problem-undeclared-function.pddl",
        "undeclared function 'dist' in the initial state",
        "14:35",
    ),
    # types
    "unknown-type-predicate": domain(
        "domain-unknown-type-predicate.pddl", "unknown type 'robot' in (:predicates ...)", "11:17"
    ),
    "unknown-type-parameter": domain(
        "domain-unknown-type-parameter.pddl",
        "unknown type 'specimen' in the parameters of action 'pick'",
        "24:34",
    ),
    "unknown-type-objects": problem(
        "problem-unknown-type-objects.pddl", "unknown type 'place' in (:objects ...)", "6:19"
    ),
    "type-mismatch-action": domain(
        "domain-type-mismatch.pddl",
        "argument 2 of 'holding' in action 'pick' is '?w' of type waypoint, "
        "but 'holding' expects sample",
        "26:71",
    ),
    "type-mismatch-init": problem(
        "problem-type-mismatch-init.pddl",
        "argument 1 of 'sample-at' in the initial state is 'hill' of type waypoint, "
        "but 'sample-at' expects sample",
        "11:16",
    ),
    "type-cycle": domain(
        "domain-type-cycle.pddl", "cyclic type hierarchy: rover -> waypoint -> rover", "5:22"
    ),
    # duplicates
    "duplicate-predicate": domain(
        "domain-duplicate-predicate.pddl",
        "duplicate predicate 'empty' (first defined at line 11)",
        "13:6",
    ),
    "duplicate-action": domain(
        "domain-duplicate-action.pddl",
        "duplicate action 'pick' (first defined at line 23)",
        "29:12",
    ),
    "duplicate-object": problem(
        "problem-duplicate-object.pddl", "duplicate object 'hill' (first defined at line 6)", "8:5"
    ),
    "duplicate-parameter": domain(
        "domain-duplicate-parameter.pddl", "duplicate parameter '?s' in action 'drop'", "30:41"
    ),
    "duplicate-type": domain("domain-duplicate-type.pddl", "duplicate type 'rover'", "4:33"),
    "duplicate-constant": domain(
        "domain-duplicate-constant.pddl", "duplicate constant 'base'", "5:31"
    ),
    "wrong-domain": problem(
        "problem-wrong-domain.pddl",
        "problem is for domain 'rovers', but the domain file defines 'mini-rover'",
        "3:12",
    ),
    # unsupported features
    "unsupported-numeric-comparison": domain(
        "domain-unsupported-numeric-comparison.pddl",
        "'<' is not supported (:numeric-fluents)",
        "20:24",
    ),
    "unsupported-derived": domain(
        "domain-unsupported-derived.pddl",
        "':derived' is not supported (:derived-predicates)",
        "17:3",
    ),
    "unsupported-durative-action": domain(
        "domain-unsupported-durative-action.pddl",
        "':durative-action' is not supported (:durative-actions)",
        "29:3",
    ),
    "unsupported-increase-fluent": domain(
        "domain-unsupported-increase-fluent.pddl",
        "'increase' of a fluent other than total-cost is not supported (:numeric-fluents)",
        "21:18",
    ),
    "unsupported-timed-literal": problem(
        "problem-unsupported-timed-literal.pddl",
        "'at' is not supported (:timed-initial-literals)",
        "11:5",
    ),
    # the same checks inside ADL formulas and effects
    "adl-undeclared-predicate-forall": domain(
        "domain-adl-undeclared-predicate-forall.pddl",
        "undeclared predicate 'parked' in action 'drop'",
        "32:60",
    ),
    "adl-unscoped-variable": domain(
        "domain-adl-unscoped-variable.pddl", "undeclared variable '?o' in action 'drop'", "31:79"
    ),
    "adl-type-mismatch-when": domain(
        "domain-adl-type-mismatch-when.pddl",
        "argument 1 of 'at' in action 'drop' is '?s' of type sample, but 'at' expects rover",
        "32:73",
    ),
    "adl-wrong-arity-forall-effect": domain(
        "domain-adl-wrong-arity-forall-effect.pddl",
        "predicate 'stored' takes 1 argument(s), 2 given in action 'drop'",
        "32:90",
    ),
    # plans
    "plan-unknown-action": plan("plan-unknown-action.plan", "step 2: unknown action 'fly'", "3:2"),
    "plan-wrong-arg-count": plan(
        "plan-wrong-arg-count.plan", "step 3: 'pick' takes 3 argument(s), 2 given", "4:1"
    ),
    "plan-unknown-object": plan(
        "plan-unknown-object.plan", "step 2: unknown object 'volcano'", "3:15"
    ),
    "plan-wrong-type": plan(
        "plan-wrong-type.plan",
        "step 3: argument 1 of 'pick' (?r) must be rover, but 's1' is sample",
        "4:7",
    ),
    "plan-malformed-line": plan(
        "plan-malformed-line.plan",
        "expected a plan step '(action arg ...)', found 'move r1 hill crater'",
        "3:1",
    ),
    "plan-empty-step": plan("plan-empty-step.plan", "empty plan step '()'", "3:3"),
    # files
    "missing-domain-file": domain("no-such-domain.pddl", "no such file", None),
    "missing-plan-file": plan("no-such.plan", "no such file", None),
    # a cost function the plan needs but the problem gives no value for
    "missing-cost-value": Case(
        problem="problem-missing-cost-value.pddl",
        plans=("plan-needs-missing-cost.plan",),
        at="plan-needs-missing-cost.plan",
        message="step 2: the cost (distance hill crater) of 'move' has no value in "
        "problem-missing-cost-value.pddl",
        where="3:1",
    ),
}


@dataclass(frozen=True)
class Accepted:
    """A file that earlier versions refused and that now loads: ADL, or an IPC quirk that Fast
    Downward and VAL read; the warnings it must give (``LINE:COL`` and a message substring)."""

    domain: str = BASE_DOMAIN
    problem: str = BASE_PROBLEM
    warnings: tuple[tuple[str, str, str], ...] = ()  # (file, LINE:COL, message substring)


def _warn(file: str, where: str, requirement: str) -> tuple[str, str, str]:
    return (file, where, f"requirement '{requirement}' is used but not declared")


ACCEPTED: dict[str, Accepted] = {
    "forall": Accepted(
        domain="domain-unsupported-forall.pddl",
        warnings=(_warn("domain-unsupported-forall.pddl", "32:24", ":universal-preconditions"),),
    ),
    "exists": Accepted(
        domain="domain-unsupported-exists.pddl",
        warnings=(_warn("domain-unsupported-exists.pddl", "25:24", ":existential-preconditions"),),
    ),
    "or": Accepted(
        domain="domain-unsupported-or.pddl",
        warnings=(_warn("domain-unsupported-or.pddl", "31:24", ":disjunctive-preconditions"),),
    ),
    "when": Accepted(
        domain="domain-unsupported-when.pddl",
        warnings=(_warn("domain-unsupported-when.pddl", "32:51", ":conditional-effects"),),
    ),
    "negated-and": Accepted(
        domain="domain-unsupported-negated-and.pddl",
        warnings=(
            _warn("domain-unsupported-negated-and.pddl", "31:53", ":disjunctive-preconditions"),
        ),
    ),
    "forall-goal": Accepted(
        problem="problem-unsupported-forall-goal.pddl",
        warnings=(
            _warn("problem-unsupported-forall-goal.pddl", "17:15", ":universal-preconditions"),
        ),
    ),
    "type-under-two-parents": Accepted(
        domain="domain-quirk-two-parents.pddl",
        warnings=(
            (
                "domain-quirk-two-parents.pddl",
                "4:42",
                "type 'rover' is listed under a second parent; helm-cli keeps its first parent",
            ),
        ),
    ),
    "object-redeclared": Accepted(
        domain="domain-quirk-object-redeclared.pddl",
        warnings=(
            (
                "domain-quirk-object-redeclared.pddl",
                "4:11",
                "'object' is the root type and is listed again",
            ),
        ),
    ),
    "undeclared-typing": Accepted(
        domain="domain-missing-requirement.pddl",
        warnings=(_warn("domain-missing-requirement.pddl", "4:3", ":typing"),),
    ),
}


def _path(name: str) -> str:
    return str(ERRORS / name)


def _tracebacklimit() -> object:
    return getattr(sys, "tracebacklimit", _MISSING)


def _check_error_output(stderr: str, case: Case) -> None:
    lines = stderr.splitlines()
    assert lines, "nothing on stderr"
    assert len(lines) <= 2, f"expected one error line and at most one hint:\n{stderr}"
    first = lines[0]
    location = _path(case.culprit()) + (f":{case.where}" if case.where else "")
    assert first.startswith(f"error: {location}: "), first
    assert case.message in first, first
    if len(lines) == 2:
        assert lines[1].startswith("  hint: "), lines[1]
    assert "Traceback" not in stderr


@pytest.mark.parametrize("case", list(CASES.values()), ids=list(CASES))
def test_error_case(case: Case) -> None:
    before = _tracebacklimit()
    result = CliRunner().invoke(cli, ["validate", *map(_path, case.files())])
    assert _tracebacklimit() == before
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    assert result.stdout == ""
    _check_error_output(result.stderr, case)


@pytest.mark.parametrize("case", list(ACCEPTED.values()), ids=list(ACCEPTED))
def test_accepted_case(case: Accepted) -> None:
    """Loads (exit 0 or 1: the plan's verdict), with exactly the expected warnings on stderr,
    none on a --json stdout, which stays one JSON document."""
    args = ["validate", _path(case.domain), _path(case.problem), _path(BASE_PLAN)]
    result = CliRunner().invoke(cli, args)
    assert result.exit_code in (0, 1), result.output
    lines = result.stderr.splitlines()
    expected = [f"warning: {_path(f)}:{where}: " for f, where, _ in case.warnings]
    assert len(lines) == len(expected), result.stderr
    for line, prefix, (_, _, message) in zip(lines, expected, case.warnings, strict=True):
        assert line.startswith(prefix), line
        assert message in line, line
    as_json = CliRunner().invoke(cli, [*args, "--json"])
    assert json.loads(as_json.stdout)["plans"]
    assert "warning" not in as_json.stdout


def test_every_corpus_file_has_a_case() -> None:
    used = {name for case in CASES.values() for name in case.files()}
    used |= {name for case in ACCEPTED.values() for name in (case.domain, case.problem)}
    on_disk = {p.name for p in ERRORS.iterdir() if p.is_file()}
    assert on_disk - used == set()
    assert len(on_disk - {BASE_DOMAIN, BASE_PROBLEM, BASE_PLAN}) >= 30


def test_syntax_error_in_a_real_process() -> None:
    case = CASES["syntax-unbalanced-parens"]
    result = subprocess.run(
        [sys.executable, "-m", "helm_cli", "validate", *map(_path, case.files())],
        capture_output=True,
        text=True,
        cwd=REPO,
        timeout=120,
        check=False,
    )
    assert result.returncode == 2, result.stderr
    assert result.stdout == ""
    assert "Traceback" not in result.stderr
    _check_error_output(result.stderr, case)


def test_base_task_loads() -> None:
    before = _tracebacklimit()
    task = load_task(ERRORS / BASE_DOMAIN, ERRORS / BASE_PROBLEM)
    assert _tracebacklimit() == before
    domain = task.domain
    assert domain.name == "mini-rover"
    assert set(domain.actions) == {"move", "pick", "drop"}
    assert domain.constants == {"base": "waypoint"}
    assert domain.uses_action_costs
    assert domain.actions["move"].equalities  # (not (= ?from ?to))
    assert any(not lit.positive for lit in domain.actions["drop"].pre)
    assert task.problem.function_values[("distance", "hill", "crater")] == 3.0


@pytest.mark.parametrize("semantics", ["noop", "strict"])
def test_base_plan_is_valid(semantics: str) -> None:
    args = [_path(BASE_DOMAIN), _path(BASE_PROBLEM), _path(BASE_PLAN), "--semantics", semantics]
    result = CliRunner().invoke(cli, ["validate", *args])
    assert result.exit_code == 0, result.output
    assert result.stderr == ""
    assert "valid" in result.stdout


@pytest.mark.slow
def test_all_ipc_problems_load(ipc: Path) -> None:
    before = _tracebacklimit()
    for name in IPC_DOMAINS:
        problems = sorted(p for p in (ipc / name).glob("*.pddl") if p.name != "domain.pddl")
        assert problems, f"no problems for {name}"
        for path in problems:
            task = load_task(ipc / name / "domain.pddl", path)
            assert task.problem.goal, path
    assert _tracebacklimit() == before


def _adl_root() -> Path | None:
    import os

    explicit = os.environ.get("HELM_BENCHMARKS_ADL")
    if explicit:
        return Path(explicit)
    ipc = Path(os.environ.get("HELM_BENCHMARKS", str(REPO.parent / "shared/benchmarks/ipc")))
    if not ipc.is_absolute():
        ipc = REPO / ipc
    return ipc.parent / "ipc-adl"


ADL_DOMAINS = (
    "airport-adl",
    "assembly",
    "miconic-fulladl",
    "openstacks-opt08-adl",
    "schedule",
    "trucks",
)


@pytest.mark.slow
@pytest.mark.parametrize("name", ADL_DOMAINS)
def test_all_ipc_adl_problems_load(name: str) -> None:
    import warnings

    root = _adl_root()
    if root is None or not (root / name).is_dir():
        pytest.skip(f"ADL benchmarks not found at {root} (set HELM_BENCHMARKS_ADL)")
    problems = sorted(p for p in (root / name).glob("*.pddl") if p.name != "domain.pddl")
    assert len(problems) == 12
    for path in problems:
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # these files need no quirk: no warning either
            task = load_task(root / name / "domain.pddl", path)
        assert task.problem.goal or task.problem.goal_condition is not None
        assert task.adl
