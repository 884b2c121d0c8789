"""SEMANTICS.md §7's cost counting on a domain written for it, and ADL model-update names."""

from __future__ import annotations

from conftest import DATA

from helm_cli.costs import UpdateKind, model_updates, updates_costs
from helm_cli.loading.load import load_task

COUNT = DATA / "adl"


def _task():  # type: ignore[no-untyped-def]
    return load_task(COUNT / "count-domain.pddl", COUNT / "count-problem.pddl")


def test_counting_rules() -> None:
    task = _task()
    # served: precondition (not (served ?x)), (served ?p), (served ?q) (two variable names count
    # twice); condition (not (served ?x)); add (served ?x); goal (served ?p) once (quantified)
    # lift: once in the precondition although written twice, once in an effect condition
    # boarded: (boarded ?x) under imply stays positive; condition, add and delete once each
    assert updates_costs(task, ["served", "lift", "boarded"]) == {
        "served": 6.0,
        "lift": 2.0,
        "boarded": 4.0,
    }
    kinds = [u.kind for u in model_updates(task, "boarded")]
    assert kinds == [
        UpdateKind.PRECONDITION,
        UpdateKind.CONDITION,
        UpdateKind.ADD_EFFECT,
        UpdateKind.DELETE_EFFECT,
    ]
    served = {(u.kind, u.literal) for u in model_updates(task, "served")}
    assert (UpdateKind.NEGATIVE_PRECONDITION, "(not (served ?x))") in served
    assert (UpdateKind.NEGATIVE_CONDITION, "(not (served ?x))") in served
    assert (UpdateKind.GOAL, "(served ?p)") in served


def test_condition_update_names_the_guarded_effect() -> None:
    names = [u.name for u in model_updates(_task(), "boarded")]
    assert "board-has-condition-boarded-in-effect-boarded" in names
    sentence = next(u for u in model_updates(_task(), "lift") if u.kind is UpdateKind.CONDITION)
    assert sentence.sentence() == "'board' has an effect (served) only when (lift) holds."
