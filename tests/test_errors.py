"""The error corpus: every broken input gives one located ``error:`` line, exit 2, no traceback.

Each file in ``tests/errors/`` breaks one thing; most break one place of the valid
``base-domain.pddl``/``base-problem.pddl`` task (run with ``base.plan``). A case names the files
to pass, the file the error must point into, a substring of the message and the exact
``LINE:COL`` (``None`` where the source gives no position, e.g. a missing file).
"""

from __future__ import annotations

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
    "missing-requirement": domain(
        "domain-missing-requirement.pddl", "missing requirement ':typing'", "3:3"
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
    "unsupported-forall": domain(
        "domain-unsupported-forall.pddl",
        "'forall' is not supported (:universal-preconditions)",
        "32:24",
    ),
    "unsupported-exists": domain(
        "domain-unsupported-exists.pddl",
        "'exists' is not supported (:existential-preconditions)",
        "25:24",
    ),
    "unsupported-or": domain(
        "domain-unsupported-or.pddl", "'or' is not supported (:disjunctive-preconditions)", "31:24"
    ),
    "unsupported-when": domain(
        "domain-unsupported-when.pddl", "'when' is not supported (:conditional-effects)", "32:51"
    ),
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
    "unsupported-negated-and": domain(
        "domain-unsupported-negated-and.pddl",
        "negation of a conjunction is not supported (:disjunctive-preconditions)",
        "31:53",
    ),
    "unsupported-timed-literal": problem(
        "problem-unsupported-timed-literal.pddl",
        "'at' is not supported (:timed-initial-literals)",
        "11:5",
    ),
    "unsupported-forall-goal": problem(
        "problem-unsupported-forall-goal.pddl",
        "'forall' is not supported (:universal-preconditions)",
        "17:15",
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


def test_every_corpus_file_has_a_case() -> None:
    used = {name for case in CASES.values() for name in case.files()}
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
