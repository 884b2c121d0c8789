"""Abstract models written as PDDL: what a user at node ``Λ`` believes the task to be.

Literals over ``Λ`` are projected out everywhere. Under ``noop`` an action whose precondition
mentioned ``Λ`` becomes non-deterministic, ``(oneof (and EFFECTS) (and))`` with
``:non-deterministic`` (FOND PDDL, the paper's ND effect); under ``strict`` the deterministic
projection is written, which classical planners and unified-planning read as is.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

from helm_cli.errors import SourceLocation, UnsupportedError
from helm_cli.loading.task import (
    ActionSchema,
    AtomSchema,
    ConditionalEffect,
    Formula,
    Task,
    TypedName,
    atom_text,
    formula_literals,
    formula_text,
    literal_text,
    typed_text,
)
from helm_cli.render import number
from helm_cli.semantics.validation import Semantics


@dataclass(frozen=True)
class AbstractFiles:
    domain: str
    problem: str
    uncertain_actions: tuple[str, ...]


def save(files: AbstractFiles, folder: Path) -> tuple[Path, Path]:
    """Write ``folder/domain.pddl`` and ``folder/problem.pddl``, creating the folder."""
    folder.mkdir(parents=True, exist_ok=True)
    domain, problem = folder / "domain.pddl", folder / "problem.pddl"
    domain.write_text(files.domain, encoding="utf-8")
    problem.write_text(files.problem, encoding="utf-8")
    return domain, problem


def _typed(items: Iterable[TypedName], variables: bool = True, typing: bool = True) -> str:
    parts = []
    for item in items:
        name = item.name if item.name.startswith("?") or not variables else f"?{item.name}"
        if not typing:
            parts.append(name)
            continue
        t = item.types[0] if len(item.types) == 1 else "(either " + " ".join(item.types) + ")"
        parts.append(f"{name} - {t}")
    return " ".join(parts)


def _types_block(task: Task) -> str:
    by_parent: dict[str, list[str]] = {}
    for child, parent in task.domain.parent.items():
        by_parent.setdefault(parent, []).append(child)
    groups = [" ".join(children) + f" - {parent}" for parent, children in by_parent.items()]
    return "  (:types " + "\n          ".join(groups) + ")\n" if groups else ""


def _conj(parts: list[str], indent: str) -> str:
    if not parts:
        return "(and)"
    return "(and\n" + "".join(f"{indent}  {p}\n" for p in parts) + f"{indent})"


def _action(
    schema: ActionSchema,
    hidden: frozenset[str],
    semantics: Semantics,
    costs: bool,
    typing: bool,
    file: str = "",
) -> tuple[str, bool]:
    pre = [lit.text() for lit in schema.pre if lit.atom.predicate not in hidden]
    pre += [eq.text() for eq in schema.equalities]
    effects = [atom_text(a) for a in schema.add if a.predicate not in hidden]
    effects += [f"(not {atom_text(a)})" for a in schema.delete if a.predicate not in hidden]
    uncertain = any(lit.atom.predicate in hidden for lit in schema.pre)
    if schema.adl:
        _check_writable(schema, hidden, file)
        if schema.condition is not None:
            pre.append(formula_text(schema.condition))
        effects += [e for e in map(lambda e: _conditional(e, hidden), schema.effects) if e]
    cost = ""
    if costs and schema.cost is not None:
        term = schema.cost
        amount = (
            str(number(term.constant))
            if term.constant is not None
            else atom_text(AtomSchema(term.function or "", term.args))
        )
        cost = f"(increase (total-cost) {amount})"
    if uncertain and semantics is Semantics.NOOP and effects:
        body = [f"(oneof {_conj(effects, '        ')} (and))"]
    else:
        body = effects
    if cost:
        body.append(cost)
    text = (
        f"  (:action {schema.name}\n"
        f"    :parameters ({_typed(schema.params, typing=typing)})\n"
        f"    :precondition {_conj(pre, '    ')}\n"
        f"    :effect {_conj(body, '    ')})\n"
    )
    return text, uncertain


def _mentions(formula: Formula | None, hidden: frozenset[str]) -> bool:
    return formula is not None and any(
        lit.atom.predicate in hidden for lit in formula_literals(formula)
    )


def _check_writable(schema: ActionSchema, hidden: frozenset[str], file: str) -> None:
    """SEMANTICS.md §7: a formula over dropped predicates projects to "not certainly false"
    (∃ over the unknown atoms) and an unknown condition to (when c|Λ (oneof e (and))); PDDL as
    `pddl` reads it has neither, so say so rather than write something else."""
    where = ""
    if _mentions(schema.condition, hidden):
        where = "its precondition formula"
    elif any(_mentions(e.condition, hidden) for e in schema.effects):
        where = "an effect condition"
    if where:
        raise UnsupportedError(
            f"cannot write the abstract action '{schema.name}': {where} mentions a dropped "
            "predicate, and its exact projection (SEMANTICS.md §7) has no PDDL form that `pddl` "
            "reads",
            SourceLocation(file, schema.line),
            "lattice and explain decide such models exactly; to write a domain, keep the "
            "predicates of formulas and effect conditions concrete",
        )


def _conditional(effect: ConditionalEffect, hidden: frozenset[str]) -> str:
    parts = [atom_text(a) for a in effect.add if a.predicate not in hidden]
    parts += [f"(not {atom_text(a)})" for a in effect.delete if a.predicate not in hidden]
    if not parts:
        return ""
    body = parts[0] if len(parts) == 1 else "(and " + " ".join(parts) + ")"
    if effect.condition is not None:
        body = f"(when {formula_text(effect.condition)} {body})"
    if effect.variables:
        body = f"(forall ({typed_text(effect.variables)}) {body})"
    return body


def write_abstract(
    task: Task, hidden_predicates: Iterable[str], semantics: Semantics, label: str
) -> AbstractFiles:
    hidden = frozenset(hidden_predicates)
    domain = task.domain
    typing = bool(domain.parent)
    actions, uncertain = [], []
    for schema in domain.actions.values():
        text, is_uncertain = _action(
            schema, hidden, semantics, domain.uses_action_costs, typing, domain.file
        )
        actions.append(text)
        if is_uncertain:
            uncertain.append(schema.name)
    fond = semantics is Semantics.NOOP and any("(oneof" in a for a in actions)
    reqs = [":strips", ":typing"] if typing else [":strips"]
    negative_goal = any(not positive for _, positive in task.problem.goal)
    if negative_goal or any(not lit.positive for a in domain.actions.values() for lit in a.pre):
        reqs.append(":negative-preconditions")
    if any(a.equalities for a in domain.actions.values()):
        reqs.append(":equality")
    if task.adl:
        reqs.append(":adl")
        if _mentions(task.problem.goal_condition, hidden):
            raise UnsupportedError(
                "cannot write the abstract goal: its formula mentions a dropped predicate, and "
                "its projection (SEMANTICS.md §7) has no PDDL form that `pddl` reads",
                SourceLocation(task.problem.file),
                "keep the goal's predicates concrete to write a domain",
            )
    if domain.uses_action_costs:
        reqs.append(":action-costs")
        if any(a.cost and a.cost.function for a in domain.actions.values()):
            reqs.append(":numeric-fluents")  # `pddl` 0.5 wants it for (increase (total-cost) (f))
    if fond:
        reqs.append(":non-deterministic")
    predicates = [
        f"    ({sig.name}{' ' + _typed(sig.params, typing=typing) if sig.params else ''})"
        for sig in domain.predicates.values()
        if sig.name not in hidden
    ]
    constants = _typed(
        (TypedName(c, (t,)) for c, t in domain.constants.items()), variables=False, typing=typing
    )
    functions = ""
    if domain.uses_action_costs:
        fs = [
            f"({name}{''.join(f' ?a{i}' for i in range(arity))}) - number"
            for name, arity in domain.functions.items()
        ]
        functions = "  (:functions " + "\n              ".join(fs) + ")\n"
    domain_text = (
        f"; abstract model of domain '{domain.name}' ({label}); dropped predicates: "
        f"{', '.join(sorted(hidden)) or 'none'}; "
        f"written by helm-cli under {semantics.value} semantics\n"
        f"(define (domain {domain.name})\n"
        f"  (:requirements {' '.join(reqs)})\n"
        + _types_block(task)
        + (f"  (:constants {constants})\n" if constants else "")
        # PDDL's grammar wants at least one predicate in the section: omit it when all are dropped
        + ("  (:predicates\n" + "\n".join(predicates) + ")\n" if predicates else "")
        + functions
        + "\n".join(actions)
        + ")\n"
    )
    problem = task.problem
    init = sorted(atom_text(a) for a in problem.init if a[0] not in hidden)
    init += [f"(= {atom_text(k)} {number(v)})" for k, v in sorted(problem.function_values.items())]
    goal = [literal_text(a, positive) for a, positive in problem.goal if a[0] not in hidden]
    if problem.goal_condition is not None:
        goal.append(formula_text(problem.goal_condition))
    objects = _typed(
        (TypedName(o, (t,)) for o, t in problem.objects.items() if o not in domain.constants),
        variables=False,
        typing=typing,
    )
    problem_text = (
        f"; abstract problem for '{problem.name}' ({label})\n"
        f"(define (problem {problem.name})\n"
        f"  (:domain {domain.name})\n"
        + (f"  (:objects {objects})\n" if objects else "")
        + "  (:init\n"
        + "".join(f"    {a}\n" for a in init)
        + "  )\n"
        + f"  (:goal {_conj(goal, '  ')})"
        + ("\n  (:metric minimize (total-cost))" if domain.uses_action_costs else "")
        + ")\n"
    )
    return AbstractFiles(domain_text, problem_text, tuple(uncertain))
