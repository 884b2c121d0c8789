"""`pddl` problem AST → our :class:`Problem`, with the checks `pddl` does not make."""

from __future__ import annotations

from typing import Any

from helm_cli.errors import PDDLSemanticError
from helm_cli.loading.build import DomainBuilder, flatten_and, types_of
from helm_cli.loading.locate import Locator
from helm_cli.loading.sexpr import SList
from helm_cli.loading.task import Domain, Formula, GroundAtom, JunctionFormula, Problem


def build_problem(ast: Any, domain: Domain, locator: Locator, builder: DomainBuilder) -> Problem:
    from pddl.logic.base import Not
    from pddl.logic.functions import EqualTo as FunctionEqualTo
    from pddl.logic.predicates import Predicate

    if str(ast.domain_name) != domain.name:
        raise PDDLSemanticError(
            f"problem is for domain '{ast.domain_name}', but the domain file defines "
            f"'{domain.name}'",
            locator.token(locator.section(":domain"), str(ast.domain_name)),
            "pass the matching domain file",
        )
    objects: dict[str, str] = {}
    objects_scope = locator.section(":objects")
    for obj in sorted(ast.objects, key=lambda o: locator.position(":objects", str(o.name))):
        t = types_of(obj)[0]
        builder._check_types((t,), objects_scope, "(:objects ...)")
        objects[str(obj.name)] = t
    known = {**domain.constants, **objects}
    init_scope = locator.section(":init")
    goal_scope = locator.section(":goal")

    def check_objects(name: str, args: tuple[str, ...], scope: SList | None, context: str) -> None:
        for i, arg in enumerate(args):
            if arg not in known:
                raise PDDLSemanticError(
                    f"unknown object '{arg}' in {context}",
                    locator.argument(scope, name, args, i),
                    "declare it in (:objects ...) of the problem or (:constants ...) of the domain",
                )

    def check_function(name: str, args: tuple[str, ...]) -> None:
        arity = domain.functions.get(name)
        if arity is None:
            declared = ", ".join(domain.functions) or "none"
            raise PDDLSemanticError(
                f"undeclared function '{name}' in the initial state",
                locator.atom(init_scope, name, args),
                f"declare it in (:functions ...) of the domain; declared: {declared}",
            )
        if arity != len(args):
            raise PDDLSemanticError(
                f"function '{name}' takes {arity} argument(s), {len(args)} given "
                "in the initial state",
                locator.atom(init_scope, name, args),
                "check the function's declaration in (:functions ...) of the domain",
            )

    def ground(pred: Any, scope: SList | None, context: str) -> GroundAtom:
        args = tuple(str(t.name) for t in pred.terms)
        check_objects(str(pred.name), args, scope, context)
        builder.check_atom(str(pred.name), [(known[a],) for a in args], args, scope, context)
        return (str(pred.name), *args)

    init: set[GroundAtom] = set()
    values: dict[GroundAtom, float] = {}
    for fact in ast.init:
        if isinstance(fact, FunctionEqualTo):
            function, value = fact.operands
            fname, fargs = str(function.name), tuple(str(t.name) for t in function.terms)
            check_function(fname, fargs)
            check_objects(fname, fargs, init_scope, "the initial state")
            values[(fname, *fargs)] = float(value.value)
        elif isinstance(fact, Predicate):
            init.add(ground(fact, init_scope, "the initial state"))

    def resolve(term: Any, variables: dict[str, tuple[str, ...]]) -> tuple[str, tuple[str, ...]]:
        from pddl.logic.terms import Variable

        if isinstance(term, Variable):
            text = f"?{term.name}"
            if text not in variables:
                raise PDDLSemanticError(
                    f"undeclared variable '{text}' in the goal",
                    locator.unbound(goal_scope, text),
                    "declare it in the (forall ...) or (exists ...) around it",
                )
            return text, variables[text]
        name = str(term.name)
        if name not in known:
            raise PDDLSemanticError(
                f"unknown object '{name}' in the goal",
                locator.token(goal_scope, name),
                "declare it in (:objects ...) of the problem or (:constants ...) of the domain",
            )
        return name, (known[name],)

    goal: list[tuple[GroundAtom, bool]] = []
    conditions: list[Formula] = []
    for part in flatten_and(ast.goal):
        positive = not isinstance(part, Not)
        inner = part.argument if isinstance(part, Not) else part
        if not isinstance(inner, Predicate):
            conditions.append(builder.formula(part, "the goal", goal_scope, {}, resolve))
            continue
        goal.append((ground(inner, goal_scope, "the goal"), positive))
    goal_condition: Formula | None = None
    if len(conditions) == 1:
        goal_condition = conditions[0]
    elif conditions:
        goal_condition = JunctionFormula(True, tuple(conditions))
    return Problem(
        name=str(ast.name),
        file=locator.file,
        domain_name=str(ast.domain_name),
        objects=objects,
        init=frozenset(init),
        goal=tuple(dict.fromkeys(goal)),
        function_values=values,
        goal_condition=goal_condition,
    )
