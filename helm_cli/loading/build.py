"""`pddl` AST → our :class:`Domain` and :class:`Problem`, with the checks `pddl` does not make.

`pddl` 0.5 accepts undeclared predicates, wrong arities, undeclared variables and ill-typed
arguments. Each check here raises a :class:`PDDLSemanticError` that points at the symbol in the
user's file, found through the positioned S-expression tree.
"""

from __future__ import annotations

import copy
from collections.abc import Callable, Iterable, Iterator
from typing import Any

from helm_cli.errors import PDDLSemanticError, SourceLocation, UnsupportedError
from helm_cli.loading.locate import Locator
from helm_cli.loading.normalise import OBJECT_ALIAS
from helm_cli.loading.sexpr import SList, Token
from helm_cli.loading.task import (
    ROOT_TYPE,
    ActionSchema,
    AtomFormula,
    AtomSchema,
    ConditionalEffect,
    CostTerm,
    Domain,
    EqualitySchema,
    Formula,
    ImplyFormula,
    JunctionFormula,
    LiteralSchema,
    NotFormula,
    PredicateSig,
    QuantifiedFormula,
    TypedName,
    is_subtype,
)


def types_of(term: Any) -> tuple[str, ...]:
    tags = sorted(
        ROOT_TYPE if str(t) == OBJECT_ALIAS else str(t)
        for t in getattr(term, "type_tags", ()) or ()
    )
    return tuple(dict.fromkeys(tags)) if tags else (ROOT_TYPE,)


Resolver = Callable[[Any, dict[str, tuple[str, ...]]], tuple[str, tuple[str, ...]]]


def _is_literal(part: Any) -> bool:
    from pddl.logic.base import Not
    from pddl.logic.predicates import EqualTo, Predicate

    inner = part.argument if isinstance(part, Not) else part
    return isinstance(inner, Predicate | EqualTo)


class _AllOrNothing:
    """Marks that the effects just flattened came from ``(oneof (and EFFECTS) (and))``."""


def flatten_and(formula: Any, all_or_nothing: bool = False) -> Iterator[Any]:
    """Conjuncts of ``formula``; with ``all_or_nothing``, the "all" branch of a FOND effect too.

    structure.py has already refused every other shape of ``oneof``.
    """
    from pddl.logic.base import And, OneOf

    if formula is None:
        return
    if isinstance(formula, And):
        for operand in formula.operands:
            yield from flatten_and(operand, all_or_nothing)
    elif all_or_nothing and isinstance(formula, OneOf):
        yield _AllOrNothing()
        yield from flatten_and(formula.operands[0])
    else:
        yield formula


class _Effects:
    """Effects collected while walking an action's :effect: unconditional literals, and one
    conditional effect per (quantified variables, condition) in order of first appearance."""

    def __init__(self) -> None:
        self.plain: list[tuple[AtomSchema, bool]] = []
        self.groups: dict[
            tuple[tuple[TypedName, ...], Formula | None], list[tuple[AtomSchema, bool]]
        ] = {}
        self.cost: CostTerm | None = None

    def add(
        self,
        bound: tuple[TypedName, ...],
        condition: Formula | None,
        atom: AtomSchema,
        positive: bool,
    ) -> None:
        if not bound and condition is None:
            self.plain.append((atom, positive))
        else:
            self.groups.setdefault((bound, condition), []).append((atom, positive))

    def conditional(self) -> Iterator[ConditionalEffect]:
        for (bound, condition), literals in self.groups.items():
            yield ConditionalEffect(
                bound,
                condition,
                tuple(dict.fromkeys(a for a, p in literals if p)),
                tuple(dict.fromkeys(a for a, p in literals if not p)),
            )


class DomainBuilder:
    def __init__(self, ast: Any, locator: Locator) -> None:
        self.ast = ast
        self.loc = locator
        self.parent: dict[str, str] = {
            str(k): (str(v) if v is not None and str(v) != OBJECT_ALIAS else ROOT_TYPE)
            for k, v in (ast.types or {}).items()
            if str(k) != OBJECT_ALIAS
        }
        self.predicates: dict[str, PredicateSig] = {}
        self.constants = {
            str(c.name): types_of(c)[0]
            for c in sorted(
                ast.constants, key=lambda c: locator.position(":constants", str(c.name))
            )
        }

    def relocated(self, locator: Locator) -> DomainBuilder:
        """The same checks, pointing into another file (the problem's)."""
        other = copy.copy(self)
        other.loc = locator
        return other

    def build(self) -> Domain:
        order = self._declaration_order(":predicates")
        for pred in sorted(self.ast.predicates, key=lambda p: order.get(str(p.name), (0, 0))):
            params = tuple(TypedName(str(t.name), types_of(t)) for t in pred.terms)
            for param in params:
                self._check_types(param.types, None, "(:predicates ...)")
            self.predicates[str(pred.name)] = PredicateSig(
                str(pred.name), params, order.get(str(pred.name), (0, 0))[1]
            )
        functions = {str(f.name): len(f.terms) for f in (self.ast.functions or {})}
        actions = {str(a.name): self._action(a) for a in self.ast.actions}
        action_order = self._declaration_order(":action")
        requirements = frozenset(str(r) for r in self.ast.requirements)
        return Domain(
            name=str(self.ast.name),
            file=self.loc.file,
            requirements=requirements,
            parent=self.parent,
            constants=self.constants,
            predicates=self.predicates,
            functions=functions,
            actions=dict(sorted(actions.items(), key=lambda kv: action_order.get(kv[0], (0, 0)))),
            uses_action_costs="total-cost" in functions,
        )

    def _declaration_order(self, keyword: str) -> dict[str, tuple[int, int]]:
        """(source offset, line) of each predicate or action: the AST keeps them in sets, whose
        order changes with PYTHONHASHSEED, and everything downstream must be deterministic."""
        order: dict[str, tuple[int, int]] = {}
        if keyword == ":predicates":
            section = self.loc.section(keyword)
            nodes = [(n.items[0], n) for n in (section.lists() if section else ()) if n.items]
        else:
            nodes = [
                (n.items[1], n)
                for n in self.loc.define.lists()
                if n.head == keyword and len(n.items) > 1
            ]
        for name, node in nodes:
            if isinstance(name, Token):
                order.setdefault(name.text, (node.offset, node.line))
        return order

    def _check_types(self, types: Iterable[str], scope: SList | None, where: str) -> None:
        for t in types:
            if t != ROOT_TYPE and t not in self.parent:
                declared = ", ".join(self.parent) or "none"
                raise PDDLSemanticError(
                    f"unknown type '{t}' in {where}",
                    self.loc.type_token(scope, t),
                    f"declare it in (:types ...) of the domain; declared: {declared}",
                )

    def _compatible(self, actual: tuple[str, ...], wanted: tuple[str, ...]) -> bool:
        return any(is_subtype(self.parent, a, w) for a in actual for w in wanted)

    def _action(self, action: Any) -> ActionSchema:
        name = str(action.name)
        scope = self.loc.section(":action", name)
        params = tuple(TypedName(str(v.name), types_of(v)) for v in action.parameters)
        for param in params:
            self._check_types(param.types, None, f"the parameters of action '{name}'")
        variables = {f"?{p.name}": p.types for p in params}
        pre: list[LiteralSchema] = []
        equalities: list[EqualitySchema] = []
        conditions: list[Formula] = []
        resolve = self._action_resolver(name, scope)
        context = f"action '{name}'"
        for part in flatten_and(action.precondition):
            if not _is_literal(part):
                conditions.append(self.formula(part, context, scope, variables, resolve))
                continue
            literal = self._literal(part, name, scope, variables, "precondition")
            if isinstance(literal, EqualitySchema):
                equalities.append(literal)
            else:
                pre.append(literal)
        effects = _Effects()
        nondeterministic = False
        for part in flatten_and(action.effect, all_or_nothing=True):
            if isinstance(part, _AllOrNothing):
                nondeterministic = True
                continue
            self._effect(part, name, scope, variables, resolve, effects, (), None)
        add = [a for a, positive in effects.plain if positive]
        delete = [a for a, positive in effects.plain if not positive]
        cost = effects.cost
        condition: Formula | None = None
        if len(conditions) == 1:
            condition = conditions[0]
        elif conditions:
            condition = JunctionFormula(True, tuple(conditions))
        return ActionSchema(
            name=name,
            params=tuple(TypedName(f"?{p.name}", p.types) for p in params),
            pre=tuple(dict.fromkeys(pre)),
            equalities=tuple(dict.fromkeys(equalities)),
            add=tuple(dict.fromkeys(add)),
            delete=tuple(dict.fromkeys(delete)),
            cost=cost,
            line=scope.line if scope else 0,
            nondeterministic=nondeterministic,
            condition=condition,
            effects=tuple(effects.conditional()),
        )

    def _action_resolver(self, action: str, scope: SList | None) -> Resolver:
        def resolve(
            term: Any, variables: dict[str, tuple[str, ...]]
        ) -> tuple[str, tuple[str, ...]]:
            return self._term(term, action, scope, variables)

        return resolve

    def _effect(
        self,
        part: Any,
        action: str,
        scope: SList | None,
        variables: dict[str, tuple[str, ...]],
        resolve: Resolver,
        out: _Effects,
        bound: tuple[TypedName, ...],
        condition: Formula | None,
    ) -> None:
        """One effect of ``action``, under the quantified variables and condition around it."""
        from pddl.logic.base import And
        from pddl.logic.effects import Forall, When

        context = f"action '{action}'"
        if isinstance(part, And):
            for operand in part.operands:
                self._effect(operand, action, scope, variables, resolve, out, bound, condition)
            return
        if isinstance(part, When):
            inner = self.formula(part.condition, context, scope, variables, resolve)
            joined = inner if condition is None else JunctionFormula(True, (condition, inner))
            for operand in flatten_and(part.effect):
                self._effect(operand, action, scope, variables, resolve, out, bound, joined)
            return
        if isinstance(part, Forall):
            names = self._quantified(part.variables, scope)
            inner_vars = {**variables, **{n.name: n.types for n in names}}
            for operand in flatten_and(part.effect):
                self._effect(
                    operand, action, scope, inner_vars, resolve, out, (*bound, *names), condition
                )
            return
        if type(part).__name__ == "Increase":
            if bound or condition is not None:
                raise UnsupportedError(
                    "an action cost inside 'when' or 'forall' is not supported (:action-costs)",
                    self.loc.token(scope, "increase"),
                    "give the action one unconditional (increase (total-cost) ...)",
                )
            out.cost = self._cost(part, scope, variables)
            return
        literal = self._literal(part, action, scope, variables, "effect")
        if isinstance(literal, EqualitySchema):
            raise PDDLSemanticError(
                "equality cannot be an effect",
                self.loc.token(scope, "="),
                "remove it from :effect",
            )
        out.add(bound, condition, literal.atom, literal.positive)

    def _quantified(self, variables: Any, scope: SList | None) -> tuple[TypedName, ...]:
        names = tuple(
            TypedName(f"?{v.name}", types_of(v)) for v in sorted(variables, key=lambda v: v.name)
        )
        for n in names:
            self._check_types(n.types, None, "a quantified variable")
        return names

    def formula(
        self,
        part: Any,
        context: str,
        scope: SList | None,
        variables: dict[str, tuple[str, ...]],
        resolve: Resolver,
    ) -> Formula:
        """The checked ADL formula: every atom is declared, of the right arity and argument
        types, with its variables in scope (parameters, then the quantifiers around it)."""
        from pddl.logic.base import And, ExistsCondition, ForallCondition, Imply, Not, Or
        from pddl.logic.predicates import EqualTo, Predicate

        if isinstance(part, Not):
            return NotFormula(self.formula(part.argument, context, scope, variables, resolve))
        if isinstance(part, And | Or):
            return JunctionFormula(
                isinstance(part, And),
                tuple(self.formula(o, context, scope, variables, resolve) for o in part.operands),
            )
        if isinstance(part, Imply):
            left, right = part.operands[0], part.operands[-1]
            if len(part.operands) > 2:  # pddl folds (imply a b c) never; keep the PDDL reading
                right = Imply(*part.operands[1:])
            return ImplyFormula(
                self.formula(left, context, scope, variables, resolve),
                self.formula(right, context, scope, variables, resolve),
            )
        if isinstance(part, ExistsCondition | ForallCondition):
            names = self._quantified(part.variables, scope)
            inner = {**variables, **{n.name: n.types for n in names}}
            body = self.formula(part.condition, context, scope, inner, resolve)
            return QuantifiedFormula(isinstance(part, ForallCondition), names, body)
        if isinstance(part, EqualTo):
            left, _ = resolve(part.left, variables)
            right, _ = resolve(part.right, variables)
            return AtomFormula(AtomSchema("=", (left, right)))
        if isinstance(part, Predicate):
            args = tuple(resolve(t, variables) for t in part.terms)
            atom = AtomSchema(str(part.name), tuple(a for a, _ in args))
            self.check_atom(atom.predicate, [t for _, t in args], atom.args, scope, context)
            return AtomFormula(atom)
        raise UnsupportedError(
            f"'{part}' is not supported in a condition of {context}",
            self.loc.token(scope, str(part).split()[0].strip("(")),
            "conditions are PDDL formulas over predicates (and, or, not, imply, exists, forall, =)",
        )

    def _term(
        self, term: Any, action: str, scope: SList | None, variables: dict[str, tuple[str, ...]]
    ) -> tuple[str, tuple[str, ...]]:
        from pddl.logic.terms import Variable

        if isinstance(term, Variable):
            text = f"?{term.name}"
            if text not in variables:
                raise PDDLSemanticError(
                    f"undeclared variable '{text}' in action '{action}'",
                    self.loc.unbound(scope, text),
                    f"add '{text}' to the :parameters of '{action}'",
                )
            return text, variables[text]
        text = str(term.name)
        if text not in self.constants:
            raise PDDLSemanticError(
                f"unknown constant '{text}' in action '{action}'",
                self.loc.token(scope, text),
                "declare it in (:constants ...) or use a parameter",
            )
        return text, (self.constants[text],)

    def _literal(
        self,
        part: Any,
        action: str,
        scope: SList | None,
        variables: dict[str, tuple[str, ...]],
        where: str,
    ) -> LiteralSchema | EqualitySchema:
        from pddl.logic.base import Not
        from pddl.logic.predicates import EqualTo, Predicate

        positive = True
        if isinstance(part, Not):
            positive, part = False, part.argument
        if isinstance(part, EqualTo):
            left, _ = self._term(part.left, action, scope, variables)
            right, _ = self._term(part.right, action, scope, variables)
            return EqualitySchema(left, right, positive)
        if not isinstance(part, Predicate):
            raise PDDLSemanticError(
                f"unsupported {where} element '{part}' in action '{action}'",
                self.loc.token(scope, str(part).split()[0].strip("(")),
                "use a conjunction of literals",
            )
        args = tuple(self._term(t, action, scope, variables) for t in part.terms)
        atom = AtomSchema(str(part.name), tuple(a for a, _ in args))
        self.check_atom(
            atom.predicate, [t for _, t in args], atom.args, scope, f"action '{action}'"
        )
        return LiteralSchema(atom, positive)

    def check_atom(
        self,
        predicate: str,
        arg_types: list[tuple[str, ...]],
        args: tuple[str, ...],
        scope: SList | None,
        context: str,
    ) -> None:
        sig = self.predicates.get(predicate)

        def where() -> SourceLocation:  # only on error: locating walks the section
            return self.loc.atom(scope, predicate, args)

        if sig is None:
            declared = ", ".join(self.predicates) or "none"
            raise PDDLSemanticError(
                f"undeclared predicate '{predicate}' in {context}",
                where(),
                f"declare it in (:predicates ...); declared: {declared}",
            )
        if sig.arity != len(args):
            raise PDDLSemanticError(
                f"predicate '{predicate}' takes {sig.arity} argument(s), {len(args)} given "
                f"in {context}",
                where(),
                f"declared as {_signature(sig)}",
            )
        for i, (actual, param) in enumerate(zip(arg_types, sig.params, strict=True)):
            if not self._compatible(actual, param.types):
                raise PDDLSemanticError(
                    f"argument {i + 1} of '{predicate}' in {context} is '{args[i]}' of type "
                    f"{' or '.join(actual)}, but '{predicate}' expects {' or '.join(param.types)}",
                    self.loc.argument(scope, predicate, args, i),
                    f"declared as {_signature(sig)}; fix the argument or the declared type",
                )

    def _cost(
        self, part: Any, scope: SList | None, variables: dict[str, tuple[str, ...]]
    ) -> CostTerm:
        from pddl.logic.functions import NumericFunction, NumericValue

        amount = part.operands[1]
        if isinstance(amount, NumericValue):
            return CostTerm(constant=float(amount.value))
        if isinstance(amount, NumericFunction):
            fname = str(amount.name)
            args = []
            for term in amount.terms:
                args.append(self._term(term, "cost", scope, variables)[0])
            return CostTerm(function=fname, args=tuple(args))
        raise PDDLSemanticError(  # structure.py rejects arithmetic first; keep a clear fallback
            f"unsupported action cost '{amount}'",
            self.loc.token(scope, "increase"),
            "use a number or a static function",
        )


def _signature(sig: PredicateSig) -> str:
    """``(at ?r - rover ?w - waypoint)``: how the predicate reads in (:predicates ...)."""
    params = "".join(
        f" ?{p.name}" + (f" - {' or '.join(p.types)}" if p.types != (ROOT_TYPE,) else "")
        for p in sig.params
    )
    return f"({sig.name}{params})"
