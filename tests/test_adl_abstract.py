"""`abstract` on ADL tasks: the FOND form where `pddl` can read it, a located refusal elsewhere."""

from __future__ import annotations

from pathlib import Path

import pytest
from click.testing import CliRunner
from conftest import DATA, PLANS
from test_adl_crosscheck import adl_root
from test_adl_explain import foils_of
from test_up_crosscheck import plan_text, read_steps

from helm_cli.cli.main import cli
from helm_cli.compiling.compiled import CompiledTask, compile_plan
from helm_cli.loading.load import load_task
from helm_cli.loading.plans import parse_plan_text
from helm_cli.semantics.abstract import AbstractChecker
from helm_cli.semantics.validation import Semantics


@pytest.mark.slow
@pytest.mark.parametrize("semantics", list(Semantics), ids=lambda s: s.value)
def test_written_model_decides_as_its_node(semantics: Semantics, tmp_path: Path) -> None:
    """schedule with has-paint dropped: has-paint occurs in preconditions only as a literal, so
    the written domain keeps the formulas and conditional effects, inside (oneof ... (and))."""
    root = adl_root() / "schedule"
    if not (root / "domain.pddl").is_file():
        pytest.skip(f"ADL benchmarks not found at {root} (set HELM_BENCHMARKS_ADL)")
    domain, problem = root / "domain.pddl", root / "probschedule-2-0.pddl"
    args = ["abstract", str(domain), str(problem), "--node", "has-paint"]
    result = CliRunner().invoke(
        cli, [*args, "--semantics", semantics.value, "--out", str(tmp_path)]
    )
    assert result.exit_code == 0, result.output
    written = CompiledTask(
        load_task(tmp_path / "domain.pddl", tmp_path / "problem.pddl", allow_nondeterministic=True)
    )
    original = CompiledTask(load_task(domain, problem))
    lam = original.predicate_mask(["has-paint"])
    steps = read_steps((PLANS / "schedule" / "probschedule-2-0.plan").read_text())
    seen = set()
    for foil in [steps, *foils_of(steps)]:
        text = plan_text(foil)
        ours = AbstractChecker(original, semantics).check(
            compile_plan(original, parse_plan_text(text, "f")), lam
        )
        theirs = AbstractChecker(written, semantics).check(
            compile_plan(written, parse_plan_text(text, "f")), 0
        )
        assert ours.valid == theirs.valid, foil
        seen.add(ours.valid)
    assert seen == {True, False}


def test_formula_over_a_dropped_predicate_is_refused_with_its_position(tmp_path: Path) -> None:
    domain, problem = DATA / "adl" / "count-domain.pddl", DATA / "adl" / "count-problem.pddl"
    args = ["abstract", str(domain), str(problem), "--node", "lift", "--out", str(tmp_path)]
    result = CliRunner().invoke(cli, args)
    assert result.exit_code == 2, result.output
    first = result.stderr.splitlines()[0]
    assert first.startswith(f"error: {domain}:6: cannot write the abstract action 'board'")
    assert "Traceback" not in result.stderr
