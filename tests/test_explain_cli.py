"""`helm-cli explain` and `helm-cli batch` end to end: answers, JSON schema, exit codes, batches.

Expected answers come from reasoning about the inputs, not from helm-cli's output:

- IPC rovers p01 without its ``sample_soil`` step: ``communicate_soil_data`` can only fail if
  ``(have_soil_analysis rover0 waypoint2)`` is known to be false, and only ``sample_soil`` adds
  it; ``have_soil_analysis`` costs 2 (the paper's figure). When every predicate is abstractable
  the goal literal ``(communicated_soil_data waypoint2)`` must be revealed too (otherwise the goal
  holds whatever the foil does), cost 2 more (the add effect and the goal).
- ``tests/data/explain/gates-*``: the foil ⟨open-a, open-b⟩ is refuted by ``{r}`` (5 updates) or
  by ``{s, t}`` (2 + 2), and by nothing smaller; see the domain's comment.
- ``tests/data/explain/counter-*``: SEMANTICS.md §5.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
from click.testing import CliRunner, Result

from helm_cli.cli.main import cli

REPO = Path(__file__).resolve().parent.parent
DATA = REPO / "tests" / "data" / "explain"
PLANS = REPO / "tests" / "data" / "plans"
METHODS = ("ihs", "astar", "blind", "greedy")
OPTIMAL = ("ihs", "astar", "blind")
ROVERS_P = "have_soil_analysis,have_rock_analysis,calibrated,have_image,at_soil_sample,full,empty"
GATES = (str(DATA / "gates-domain.pddl"), str(DATA / "gates-problem.pddl"))
GATES_FOIL = str(DATA / "gates-foil.plan")
COUNTER = (
    str(DATA / "counter-domain.pddl"),
    str(DATA / "counter-problem.pddl"),
    str(DATA / "counter-foil.plan"),
)
DEMO = (
    str(REPO / "domains" / "rover-battery.pddl"),
    str(REPO / "problems" / "rover-battery.pddl"),
    str(REPO / "foils" / "rover-battery-direct.plan"),
    str(REPO / "foils" / "rover-battery-no-sample.plan"),
)
DEMO_LATTICE = str(REPO / "domains" / "rover-battery-levels.toml")


def run(*args: str) -> Result:
    return CliRunner().invoke(cli, [str(a) for a in args])


def explain_json(*args: str, code: int = 0) -> dict[str, Any]:
    result = run("explain", *args, "--json")
    assert result.exit_code == code, (result.exit_code, result.stdout, result.stderr)
    document: dict[str, Any] = json.loads(result.stdout)
    return document


def sets(document: dict[str, Any]) -> list[set[str]]:
    return [set(e["predicates"]) for e in document["explanations"]]


# IPC rovers p01: the paper's example ------------------------------------------------------


@pytest.fixture
def rovers(ipc: Path, tmp_path: Path) -> tuple[str, str, str, str]:
    """Domain, problem, the robot's plan, and the foil: that plan without its sample_soil step."""
    plan = PLANS / "rovers" / "p01.plan"
    lines = plan.read_text(encoding="utf-8").splitlines()
    kept = [line for line in lines if not line.startswith("(sample_soil ")]
    assert len(kept) == len(lines) - 1
    foil = tmp_path / "p01-no-sample-soil.plan"
    foil.write_text("\n".join(kept) + "\n", encoding="utf-8")
    domain, problem = ipc / "rovers" / "domain.pddl", ipc / "rovers" / "p01.pddl"
    return str(domain), str(problem), str(plan), str(foil)


@pytest.mark.parametrize("method", METHODS)
def test_rovers_paper_example(rovers: tuple[str, str, str, str], method: str) -> None:
    domain, problem, plan, foil = rovers
    doc = explain_json(
        domain, problem, foil, "--plan", plan, "--abstract", ROVERS_P, "--method", method
    )
    assert set(doc) >= {
        "explanations",
        "excluded_foils",
        "minimal_abstraction_set",
        "method",
        "optimal",
        "seconds",
    }
    assert doc["method"] == method
    assert doc["optimal"] is (method != "greedy")
    assert isinstance(doc["seconds"], int | float) and doc["seconds"] >= 0
    assert doc["excluded_foils"] == []
    assert set(doc["abstractable_predicates"]) == set(ROVERS_P.split(","))
    [top] = doc["minimal_abstraction_set"]
    assert set(top["unknown"]) == set(ROVERS_P.split(","))
    [explanation] = doc["explanations"]
    assert set(explanation) >= {"predicates", "cost", "size", "updates", "foils"}
    assert explanation["predicates"] == ["have_soil_analysis"]
    assert explanation["cost"] == 2
    assert explanation["size"] == 1
    assert {u["name"] for u in explanation["updates"]} == {
        "sample_soil-has-add-effect-have_soil_analysis",
        "communicate_soil_data-has-precondition-have_soil_analysis",
    }
    assert all(u["sentence"] for u in explanation["updates"])
    [failure] = explanation["foils"]
    assert failure["foil"] == foil
    assert failure["model"] == top["name"]
    assert failure["verdict"] == "invalid"
    assert "step" in failure["reason"]
    assert "(have_soil_analysis rover0 waypoint2)" in failure["reason"]
    assert any("(have_soil_analysis rover0 waypoint2)" in s for s in failure["blocked_steps"])
    assert doc["robot_plan"]["valid"] is True


@pytest.mark.parametrize("method", METHODS)
def test_rovers_every_predicate_abstractable(
    rovers: tuple[str, str, str, str], method: str
) -> None:
    domain, problem, plan, foil = rovers
    doc = explain_json(domain, problem, foil, "--plan", plan, "--method", method)
    [explanation] = doc["explanations"]
    assert set(explanation["predicates"]) == {"communicated_soil_data", "have_soil_analysis"}
    assert explanation["cost"] == 4
    assert explanation["size"] == 2
    names = {u["name"] for u in explanation["updates"]}
    assert names == {
        "sample_soil-has-add-effect-have_soil_analysis",
        "communicate_soil_data-has-precondition-have_soil_analysis",
        "communicate_soil_data-has-add-effect-communicated_soil_data",
        "goal-has-communicated_soil_data",
    }
    assert len(doc["abstractable_predicates"]) == 25


@pytest.mark.parametrize("method", OPTIMAL)
def test_rovers_the_paper_explanation_is_the_only_minimal_one(
    rovers: tuple[str, str, str, str], method: str
) -> None:
    domain, problem, _, foil = rovers
    doc = explain_json(domain, problem, foil, "--abstract", ROVERS_P, "--method", method, "-k", "3")
    assert sets(doc) == [{"have_soil_analysis"}]
    assert doc["optimal"] is True
    assert "every minimal explanation" in doc["message"]


def test_rovers_every_predicate_has_one_minimal_explanation(
    rovers: tuple[str, str, str, str],
) -> None:
    # ihs only: blind and astar must exhaust a tree over ~20 relevant predicates to prove it
    domain, problem, _, foil = rovers
    doc = explain_json(domain, problem, foil, "-k", "3")
    assert sets(doc) == [{"communicated_soil_data", "have_soil_analysis"}]
    assert doc["optimal"] is True


def test_rovers_robot_plan_as_foil_is_excluded(rovers: tuple[str, str, str, str]) -> None:
    domain, problem, plan, _ = rovers
    doc = explain_json(domain, problem, plan, "--abstract", ROVERS_P, code=1)
    assert doc["explanations"] == []
    [excluded] = doc["excluded_foils"]
    assert excluded["foil"] == plan
    assert excluded["status"] == "valid-in-concrete"
    assert excluded["reason"]


# the contract's counterexample (SEMANTICS.md §5) -----------------------------------------


@pytest.mark.parametrize("method", METHODS)
def test_counterexample_noop_reveals_both(method: str) -> None:
    doc = explain_json(*COUNTER, "--abstract", "p1,p2", "--method", method)
    assert sets(doc) == [{"p1", "p2"}]
    assert doc["explanations"][0]["cost"] == 2


@pytest.mark.parametrize("method", METHODS)
def test_counterexample_strict_reveals_one(method: str) -> None:
    doc = explain_json(*COUNTER, "--abstract", "p1,p2", "--method", method, "--semantics", "strict")
    assert sets(doc)[0] in ({"p1"}, {"p2"})
    assert doc["explanations"][0]["cost"] == 1
    assert doc["semantics"] == "strict"


def test_counterexample_strict_enumerates_both_singletons() -> None:
    doc = explain_json(*COUNTER, "--abstract", "p1,p2", "--semantics", "strict", "-k", "5")
    assert sorted(sets(doc), key=sorted) == [{"p1"}, {"p2"}]
    assert "every minimal explanation" in doc["message"]


# exit codes ---------------------------------------------------------------------------------


@pytest.mark.parametrize("method", METHODS)
def test_tiny_timeout_exits_3_with_the_incumbent(method: str) -> None:
    # --timeout 0 means no limit (like --conflict-budget 0): the smallest positive one stops
    doc = explain_json(
        *COUNTER, "--abstract", "p1,p2", "--method", method, "--timeout", "1e-9", code=3
    )
    assert doc["optimal"] is False
    assert doc["stopped"] is True
    assert sets(doc) == [{"p1", "p2"}]  # every relevant predicate: still an explanation
    assert doc["explanations"][0]["foils"][0]["verdict"] == "invalid"


def _no_heuristic(problem: Any, mask: int, last: int, pairs: Any) -> float:
    return 0.0


def test_frontier_cap_exits_3(monkeypatch: pytest.MonkeyPatch) -> None:
    from helm_cli.search import registry, tree

    def capped(problem: Any, k: int = 1, heuristic: str = "") -> Any:
        return tree.best_first(problem, k, _no_heuristic, "blind", max_frontier=1)

    monkeypatch.setitem(registry.METHODS, "blind", capped)
    result = run(
        "explain", *GATES, GATES_FOIL, "--abstract", "r,s,t", "--method", "blind", "--json"
    )
    doc = json.loads(result.stdout)
    assert doc["optimal"] is False  # the cap was hit: this much already works
    assert "frontier exceeded" in doc["message"]
    assert result.exit_code == 3
    assert doc["stopped"] is True


def test_everything_excluded_exits_1() -> None:
    doc = explain_json(*GATES, str(DATA / "gates-robot.plan"), "--abstract", "r,s,t", code=1)
    assert doc["explanations"] == []
    assert [f["status"] for f in doc["excluded_foils"]] == ["valid-in-concrete"]
    assert doc["optimal"] is False


def test_foil_invalid_everywhere_exits_1() -> None:
    # with ℙ = {ready}, which the foil never reads, it fails for every user: nobody proposes it
    doc = explain_json(*GATES, GATES_FOIL, "--abstract", "ready", code=1)
    assert [f["status"] for f in doc["excluded_foils"]] == ["valid-in-no-node"]


def bad_input(*args: str) -> str:
    """Run explain, expecting exit 2 with one error message and nothing on stdout."""
    for extra in ((), ("--json",)):
        result = run("explain", *args, *extra)
        assert result.exit_code == 2, (result.exit_code, result.stdout, result.stderr)
        assert result.stdout == ""
        assert result.stderr.startswith("error: ")
        assert "Traceback" not in result.stderr
    return result.stderr


def test_unknown_predicate_in_abstract_exits_2() -> None:
    message = bad_input(*GATES, GATES_FOIL, "--abstract", "r,bogus")
    assert "bogus" in message


@pytest.mark.parametrize(
    ("name", "text", "message"),
    [
        ("unknown.toml", "r = 1\nbogus = 2\n", "unknown predicate 'bogus'"),
        ("negative.toml", "r = -1\n", "non-negative"),
        ("string.toml", 'r = "cheap"\n', "non-negative"),
        ("syntax.toml", "r = = 1\n", "invalid TOML"),
        ("empty.toml", "", "no predicate"),
        ("negative.yaml", "r: -2\n", "non-negative"),
        ("syntax.yaml", "r: [1,\n", "invalid YAML"),
    ],
)
def test_bad_cost_file_exits_2(tmp_path: Path, name: str, text: str, message: str) -> None:
    costs = tmp_path / name
    costs.write_text(text, encoding="utf-8")
    stderr = bad_input(*GATES, GATES_FOIL, "--abstract", "r,s,t", "--costs", str(costs))
    assert message in stderr
    assert str(costs) in stderr


@pytest.mark.parametrize(
    ("name", "text"),
    [("inf.toml", "r = inf\n"), ("nan.toml", "r = nan\n"), ("inf.yaml", "r: .inf\n")],
)
@pytest.mark.parametrize("method", METHODS)
def test_non_finite_cost_exits_2(tmp_path: Path, name: str, text: str, method: str) -> None:
    # found while writing these tests: ihs crashed (exit 4), astar and blind reported cost nan
    costs = tmp_path / name
    costs.write_text(text, encoding="utf-8")
    message = bad_input(
        *GATES, GATES_FOIL, "--abstract", "r,s,t", "--costs", str(costs), "--method", method
    )
    assert "finite" in message


@pytest.mark.parametrize(
    ("semantics", "detail"),
    [
        ("noop", "goal (g) not reached; first no-op: step 2 (open-a): precondition (r)"),
        ("strict", "step 2 (open-a): precondition (r) does not hold"),
    ],
)
def test_invalid_robot_plan_exits_2(semantics: str, detail: str) -> None:
    plan = str(DATA / "gates-bad-robot.plan")
    message = bad_input(*GATES, GATES_FOIL, "--plan", plan, "--semantics", semantics)
    assert "robot's plan is invalid" in message
    assert detail in message
    assert plan in message


def test_unknown_user_level_exits_2() -> None:
    message = bad_input(*DEMO, "--lattice", DEMO_LATTICE, "--user", "nobody")
    assert "nobody" in message
    assert "operator" in message  # the hint lists the levels
    assert "no expertise level" in bad_input(*GATES, GATES_FOIL, "--user", "operator")


@pytest.mark.parametrize(
    ("option", "message"), [(("-k", "0"), "-k"), (("--timeout", "-1"), "--timeout")]
)
def test_bad_search_option_exits_2(option: tuple[str, str], message: str) -> None:
    assert message in bad_input(*GATES, GATES_FOIL, "--abstract", "r,s,t", *option)


def test_missing_foil_file_exits_2(tmp_path: Path) -> None:
    assert "no such file" in bad_input(*GATES, str(tmp_path / "missing.plan"))


# costs ---------------------------------------------------------------------------------------


def test_updates_cost_model_default() -> None:
    doc = explain_json(*GATES, GATES_FOIL, "--abstract", "r,s,t", "-k", "5")
    assert doc["costs"] == {"r": 5, "s": 2, "t": 2}
    assert sets(doc) == [{"s", "t"}, {"r"}]
    assert [e["cost"] for e in doc["explanations"]] == [4, 5]


def test_unit_cost_model_minimises_size() -> None:
    doc = explain_json(*GATES, GATES_FOIL, "--abstract", "r,s,t", "--cost-model", "unit")
    assert sets(doc) == [{"r"}]
    assert doc["explanations"][0]["cost"] == 1
    assert doc["costs"] == {"r": 1, "s": 1, "t": 1}


@pytest.mark.parametrize(
    ("name", "text", "expected", "cost"),
    [
        ("s-dear.toml", "s = 5\n", {"r"}, 5),  # {s, t} now costs 7
        ("r-cheap.toml", "# a comment\nr = 1.5\n", {"r"}, 1.5),
        ("r-cheap.yaml", "r: 1\n", {"r"}, 1),
        ("free.yaml", "s: 0\nt: 0\n", {"s", "t"}, 0),
        ("r-dear.yaml", "R: 100\ns: 3\n", {"s", "t"}, 5),  # names are case-insensitive
    ],
)
def test_cost_file_changes_the_optimum(
    tmp_path: Path, name: str, text: str, expected: set[str], cost: float
) -> None:
    costs = tmp_path / name
    costs.write_text(text, encoding="utf-8")
    for method in OPTIMAL:
        doc = explain_json(
            *GATES, GATES_FOIL, "--abstract", "r,s,t", "--costs", str(costs), "--method", method
        )
        assert sets(doc) == [expected], method
        assert doc["explanations"][0]["cost"] == cost, method
    greedy = explain_json(
        *GATES, GATES_FOIL, "--abstract", "r,s,t", "--costs", str(costs), "--method", "greedy"
    )
    assert sets(greedy)[0] in ({"r"}, {"s", "t"})  # not optimal, but a minimal explanation
    assert greedy["explanations"][0]["cost"] >= cost


def test_paper_heuristic_is_not_claimed_optimal() -> None:
    doc = explain_json(
        *GATES, GATES_FOIL, "--abstract", "r,s,t", "--method", "astar", "--heuristic", "paper"
    )
    assert doc["heuristic"] == "paper"
    assert doc["optimal"] is False
    assert sets(doc)[0] in ({"r"}, {"s", "t"})


def test_greedy_ignores_k() -> None:
    doc = explain_json(*GATES, GATES_FOIL, "--abstract", "r,s,t", "--method", "greedy", "-k", "3")
    assert len(doc["explanations"]) == 1
    assert "-k" in doc["message"]


def test_ihs_is_optimal_with_tiny_costs(tmp_path: Path) -> None:
    costs = tmp_path / "tiny.toml"
    costs.write_text("r = 0.0000003\ns = 0.0000001\nt = 0.0000001\n", encoding="utf-8")
    for method in OPTIMAL:
        doc = explain_json(
            *GATES, GATES_FOIL, "--abstract", "r,s,t", "--costs", str(costs), "--method", method
        )
        assert sets(doc) == [{"s", "t"}], method
        assert doc["explanations"][0]["cost"] == pytest.approx(2e-7), method


# custom lattice and --user -----------------------------------------------------------------


def test_demo_lattice_explains_to_the_minimal_abstraction_set() -> None:
    doc = explain_json(*DEMO[:3], "--lattice", DEMO_LATTICE)
    assert [m["name"] for m in doc["minimal_abstraction_set"]] == ["lay-user"]
    assert sets(doc) == [{"battery_level_above_75_perc"}]
    assert doc["explanations"][0]["cost"] == 3


def test_user_level_operator() -> None:
    # the operator does not know the 75% battery rule: sampling straight away looks possible.
    # The second foil communicates without sampling; the operator already knows that fails.
    doc = explain_json(*DEMO, "--lattice", DEMO_LATTICE, "--user", "operator")
    assert doc["minimal_abstraction_set"] == [
        {"name": "operator", "unknown": ["battery_level_above_75_perc"]}
    ]
    assert sets(doc) == [{"battery_level_above_75_perc"}]
    assert doc["explanations"][0]["cost"] == 3
    assert [f["foil"] for f in doc["explanations"][0]["foils"]] == [DEMO[2]]
    assert [(f["foil"], f["status"]) for f in doc["excluded_foils"]] == [
        (DEMO[3], "invalid-for-user")  # the operator already sees it fail
    ]


def test_user_level_who_already_knows_exits_1() -> None:
    # storage-naive knows the battery rule: the direct foil already fails for them
    doc = explain_json(*DEMO[:3], "--lattice", DEMO_LATTICE, "--user", "storage-naive", code=1)
    assert doc["explanations"] == []
    assert [f["status"] for f in doc["excluded_foils"]] == ["invalid-for-user"]
    assert doc["excluded_foils"][0]["reason"].startswith("already fails for storage-naive")


# output formats ------------------------------------------------------------------------------


def test_json_prints_one_document_and_nothing_else() -> None:
    result = run("explain", *GATES, GATES_FOIL, "--abstract", "r,s,t", "--json")
    assert result.exit_code == 0
    assert result.stderr == ""
    document = json.loads(result.stdout)  # the whole of stdout is one JSON value
    assert isinstance(document, dict)
    assert document["schema"] == "helm-cli/explain/1"


def test_markdown() -> None:
    result = run("explain", *GATES, GATES_FOIL, "--abstract", "r,s,t", "--markdown", "-k", "2")
    assert result.exit_code == 0
    out = result.stdout
    assert out.startswith("# Explanations for ")
    assert "## 1. Reveal " in out and "## 2. Reveal `r` (cost 5)" in out
    assert "`s`" in out and "`t`" in out
    assert "- `open-a-has-precondition-s`: " in out
    assert f"- **{GATES_FOIL}** now fails for top" in out
    assert "{" not in out.split("\n", 1)[0]


def test_text_mentions_explanation_and_minimal_abstraction_set() -> None:
    result = run(
        "explain",
        *GATES,
        GATES_FOIL,
        "--abstract",
        "r,s,t",
        "--plan",
        str(DATA / "gates-robot.plan"),
    )
    assert result.exit_code == 0
    out = result.stdout
    assert "explanation 1: reveal " in out
    first = next(line for line in out.splitlines() if line.startswith("explanation 1"))
    assert "s" in first.split("reveal ")[1] and "(cost 4, size 2)" in first
    assert "minimal abstraction set: top" in out
    assert "optimal (proven)" in out
    assert "robot plan" in out and "valid" in out
    assert "open-b-has-precondition-t" in out


# batch ------------------------------------------------------------------------------------------


@pytest.fixture
def manifest(tmp_path: Path) -> Path:
    """A manifest in its own folder, with relative paths, good and bad lines."""
    folder = tmp_path / "jobs"
    (folder / "tasks").mkdir(parents=True)
    for f in DATA.glob("*"):
        shutil.copy(f, folder / "tasks" / f.name)
    (folder / "cheap-r.toml").write_text("r = 1\n", encoding="utf-8")
    gates = {"domain": "tasks/gates-domain.pddl", "problem": "tasks/gates-problem.pddl"}
    lines = [
        json.dumps({**gates, "foils": ["tasks/gates-foil.plan"], "abstract": "r,s,t", "k": 2}),
        "this line is not JSON",
        "",
        "# a comment line",
        json.dumps({**gates, "foils": ["tasks/missing.plan"], "abstract": "r,s,t"}),
        json.dumps(
            {
                "domain": "tasks/counter-domain.pddl",
                "problem": "tasks/counter-problem.pddl",
                "foils": ["tasks/counter-foil.plan"],
                "abstract": "p1,p2",
                "method": "blind",
            }
        ),
        json.dumps(
            {
                **gates,
                "foils": ["tasks/gates-foil.plan"],
                "abstract": "r,s,t",
                "costs": "cheap-r.toml",
            }
        ),
        json.dumps({**gates, "foils": ["tasks/gates-robot.plan"]}),
    ]
    path = folder / "manifest.jsonl"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def batch(*args: str) -> tuple[int, list[dict[str, Any]], Result]:
    result = run("batch", *args)
    return result.exit_code, [json.loads(line) for line in result.stdout.splitlines()], result


def test_batch_results_in_input_order(
    manifest: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)  # relative paths resolve against the manifest's folder, not here
    code, results, _ = batch(str(manifest))
    assert code == 1  # not every line explained
    assert [r["line"] for r in results] == [1, 2, 5, 6, 7, 8]
    assert [r["ok"] for r in results] == [True, False, False, True, True, True]
    assert [r["exit_code"] for r in results] == [0, 2, 2, 0, 0, 1]
    assert "not JSON" in results[1]["error"]["message"]
    assert "no such file" in results[2]["error"]["message"]
    assert "missing.plan" in results[2]["error"]["location"]
    gates = results[0]["result"]
    assert gates["domain"] == str(manifest.parent / "tasks" / "gates-domain.pddl")
    assert sets(gates) == [{"s", "t"}, {"r"}]
    assert sets(results[3]["result"]) == [{"p1", "p2"}]
    assert results[3]["result"]["method"] == "blind"
    assert sets(results[4]["result"]) == [{"r"}]
    assert results[4]["result"]["costs"]["r"] == 1
    assert results[5]["result"]["excluded_foils"][0]["status"] == "valid-in-concrete"


def _without_seconds(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _without_seconds(v) for k, v in value.items() if k != "seconds"}
    if isinstance(value, list):
        return [_without_seconds(v) for v in value]
    return value


def test_batch_jobs_do_not_change_the_output(manifest: Path) -> None:
    code1, serial, _ = batch(str(manifest), "--jobs", "1")
    code2, parallel, _ = batch(str(manifest), "--jobs", "2")
    assert code1 == code2 == 1
    assert _without_seconds(serial) == _without_seconds(parallel)


def test_batch_output_file(manifest: Path, tmp_path: Path) -> None:
    out = tmp_path / "results.jsonl"
    code, printed, _ = batch(str(manifest), "-o", str(out))
    assert code == 1
    assert printed == []
    written = [json.loads(line) for line in out.read_text(encoding="utf-8").splitlines()]
    _, expected, _ = batch(str(manifest))
    assert _without_seconds(written) == _without_seconds(expected)


def test_batch_all_good_exits_0(tmp_path: Path) -> None:
    line = {"domain": GATES[0], "problem": GATES[1], "foils": [GATES_FOIL], "abstract": "r,s,t"}
    manifest = tmp_path / "ok.jsonl"
    manifest.write_text(json.dumps(line) + "\n" + json.dumps(line) + "\n", encoding="utf-8")
    code, results, _ = batch(str(manifest))
    assert code == 0
    assert [r["ok"] for r in results] == [True, True]


@pytest.mark.parametrize(
    ("field", "value"), [("bogus_field", 1), ("foils", "gates-foil.plan"), ("method", "magic")]
)
def test_batch_bad_fields_are_reported_per_line(tmp_path: Path, field: str, value: object) -> None:
    good = {"domain": GATES[0], "problem": GATES[1], "foils": [GATES_FOIL], "abstract": "r,s,t"}
    manifest = tmp_path / "fields.jsonl"
    manifest.write_text(
        json.dumps({**good, field: value}) + "\n" + json.dumps(good) + "\n", encoding="utf-8"
    )
    code, results, _ = batch(str(manifest))
    assert code == 1
    assert [r["ok"] for r in results] == [False, True]
    assert results[0]["error"]["message"]


# found while writing these tests: these raised TypeError/ValueError and stopped the batch
@pytest.mark.parametrize(
    ("field", "value"), [("k", "2"), ("semantics", "bogus"), ("timeout", "soon")]
)
def test_batch_wrongly_typed_fields_are_reported_per_line(
    tmp_path: Path, field: str, value: object
) -> None:
    good = {"domain": GATES[0], "problem": GATES[1], "foils": [GATES_FOIL], "abstract": "r,s,t"}
    manifest = tmp_path / "types.jsonl"
    manifest.write_text(
        json.dumps({**good, field: value}) + "\n" + json.dumps(good) + "\n", encoding="utf-8"
    )
    code, results, _ = batch(str(manifest))
    assert code == 1
    assert [r["ok"] for r in results] == [False, True]


# determinism ------------------------------------------------------------------------------------

ONELINE = (
    str(DATA / "oneline-domain.pddl"),
    str(DATA / "oneline-problem.pddl"),
    str(DATA / "oneline-foil.plan"),
)


# found while writing these tests: both depended on PYTHONHASHSEED (the AST keeps sets)
def test_predicates_on_one_line_keep_declaration_order() -> None:
    doc = explain_json(*ONELINE)
    assert doc["abstractable_predicates"] == [f"q{i}" for i in range(10)]


def test_output_does_not_depend_on_the_hash_seed() -> None:
    outputs = []
    for seed in ("0", "1", "2"):
        env = {**os.environ, "PYTHONHASHSEED": seed}
        done = subprocess.run(
            [sys.executable, "-m", "helm_cli", "explain", *ONELINE, "--json"],
            capture_output=True,
            text=True,
            env=env,
            check=False,
        )
        assert done.returncode == 0, done.stderr
        outputs.append(_without_seconds(json.loads(done.stdout)))
    assert outputs[0] == outputs[1] == outputs[2]
