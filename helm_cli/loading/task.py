"""The checked, immutable task that everything after loading works on.

Lifted names are plain strings (lower case); variables keep their ``?``. A ground atom is a tuple
``(predicate, arg1, ..., argN)``: hashable, cheap, and printable as PDDL with :func:`atom_text`.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cached_property

from helm_cli.errors import SourceLocation

GroundAtom = tuple[str, ...]

ROOT_TYPE = "object"


def atom_text(atom: GroundAtom | AtomSchema) -> str:
    parts = atom.as_tuple() if isinstance(atom, AtomSchema) else atom
    return "(" + " ".join(parts) + ")"


def literal_text(atom: GroundAtom, positive: bool) -> str:
    return atom_text(atom) if positive else f"(not {atom_text(atom)})"


def is_subtype(parent: Mapping[str, str], sub: str, sup: str) -> bool:
    """Whether type ``sub`` is ``sup`` or below it; every type is below ``object``."""
    seen: set[str] = set()
    current: str | None = sub
    while current is not None and current not in seen:
        if current == sup:
            return True
        seen.add(current)
        current = parent.get(current)
    return sup == ROOT_TYPE


@dataclass(frozen=True)
class TypedName:
    """A parameter or object with its type; several types mean PDDL's ``either``."""

    name: str
    types: tuple[str, ...] = (ROOT_TYPE,)


@dataclass(frozen=True)
class PredicateSig:
    name: str
    params: tuple[TypedName, ...]
    line: int = 0

    @property
    def arity(self) -> int:
        return len(self.params)


@dataclass(frozen=True)
class AtomSchema:
    predicate: str
    args: tuple[str, ...]

    def as_tuple(self) -> GroundAtom:
        return (self.predicate, *self.args)


@dataclass(frozen=True)
class LiteralSchema:
    atom: AtomSchema
    positive: bool = True

    def text(self) -> str:
        return literal_text(self.atom.as_tuple(), self.positive)


@dataclass(frozen=True)
class EqualitySchema:
    left: str
    right: str
    positive: bool = True

    def text(self) -> str:
        inner = f"(= {self.left} {self.right})"
        return inner if self.positive else f"(not {inner})"


@dataclass(frozen=True)
class AtomFormula:
    """An atom (or ``=`` when ``equality``) inside an ADL formula; arguments may be variables."""

    atom: AtomSchema

    @property
    def equality(self) -> bool:
        return self.atom.predicate == "="


@dataclass(frozen=True)
class NotFormula:
    argument: Formula


@dataclass(frozen=True)
class JunctionFormula:
    """``(and ...)`` when ``conjunction``, else ``(or ...)``."""

    conjunction: bool
    operands: tuple[Formula, ...]


@dataclass(frozen=True)
class ImplyFormula:
    left: Formula
    right: Formula


@dataclass(frozen=True)
class QuantifiedFormula:
    """``(forall ...)`` when ``universal``, else ``(exists ...)``."""

    universal: bool
    variables: tuple[TypedName, ...]
    body: Formula


Formula = AtomFormula | NotFormula | JunctionFormula | ImplyFormula | QuantifiedFormula


def formula_literals(formula: Formula) -> list[LiteralSchema]:
    """The literals as written (SEMANTICS.md §7): negative only directly under ``not``."""
    out: list[LiteralSchema] = []

    def walk(f: Formula) -> None:
        if isinstance(f, AtomFormula):
            if not f.equality:
                out.append(LiteralSchema(f.atom, True))
        elif isinstance(f, NotFormula):
            inner = f.argument
            if isinstance(inner, AtomFormula):
                if not inner.equality:
                    out.append(LiteralSchema(inner.atom, False))
            else:
                walk(inner)
        elif isinstance(f, JunctionFormula):
            for operand in f.operands:
                walk(operand)
        elif isinstance(f, ImplyFormula):
            walk(f.left)
            walk(f.right)
        else:
            walk(f.body)

    walk(formula)
    return out


def formula_text(formula: Formula) -> str:
    if isinstance(formula, AtomFormula):
        return atom_text(formula.atom)
    if isinstance(formula, NotFormula):
        return f"(not {formula_text(formula.argument)})"
    if isinstance(formula, JunctionFormula):
        head = "and" if formula.conjunction else "or"
        return f"({head} " + " ".join(formula_text(f) for f in formula.operands) + ")"
    if isinstance(formula, ImplyFormula):
        return f"(imply {formula_text(formula.left)} {formula_text(formula.right)})"
    head = "forall" if formula.universal else "exists"
    return f"({head} ({typed_text(formula.variables)}) {formula_text(formula.body)})"


def typed_text(names: tuple[TypedName, ...]) -> str:
    parts = []
    for n in names:
        if n.types == (ROOT_TYPE,):
            parts.append(n.name)
        elif len(n.types) == 1:
            parts.append(f"{n.name} - {n.types[0]}")
        else:
            parts.append(f"{n.name} - (either {' '.join(n.types)})")
    return " ".join(parts)


@dataclass(frozen=True)
class ConditionalEffect:
    """``(forall VARS (when CONDITION EFFECTS))``, flattened: nested ``when`` conjoin their
    conditions and nested ``forall`` concatenate their variables (SEMANTICS.md §7)."""

    variables: tuple[TypedName, ...]
    condition: Formula | None
    add: tuple[AtomSchema, ...]
    delete: tuple[AtomSchema, ...]


@dataclass(frozen=True)
class CostTerm:
    """``(increase (total-cost) N)`` or ``(increase (total-cost) (f ?x ...))`` with static ``f``."""

    constant: float | None = None
    function: str | None = None
    args: tuple[str, ...] = ()


@dataclass(frozen=True)
class ActionSchema:
    name: str
    params: tuple[TypedName, ...]
    pre: tuple[LiteralSchema, ...]
    equalities: tuple[EqualitySchema, ...]
    add: tuple[AtomSchema, ...]
    delete: tuple[AtomSchema, ...]
    cost: CostTerm | None
    line: int = 0
    # (oneof (and EFFECTS) (and)): only in abstract FOND domains that helm-cli wrote itself
    nondeterministic: bool = False
    # ADL: the precondition's conjuncts that are not literals (None: a conjunction of literals,
    # all in ``pre``/``equalities``), and the effects that are conditional or quantified
    condition: Formula | None = None
    effects: tuple[ConditionalEffect, ...] = ()

    @property
    def adl(self) -> bool:
        return self.condition is not None or bool(self.effects)

    @property
    def all_adds(self) -> tuple[AtomSchema, ...]:
        return (*self.add, *(a for e in self.effects for a in e.add))

    @property
    def all_deletes(self) -> tuple[AtomSchema, ...]:
        return (*self.delete, *(a for e in self.effects for a in e.delete))

    @property
    def arity(self) -> int:
        return len(self.params)


@dataclass(frozen=True, eq=False)
class Domain:
    name: str
    file: str
    requirements: frozenset[str]
    parent: Mapping[str, str]
    constants: Mapping[str, str]
    predicates: Mapping[str, PredicateSig]
    functions: Mapping[str, int]
    actions: Mapping[str, ActionSchema]
    uses_action_costs: bool

    def is_subtype(self, sub: str, sup: str) -> bool:
        return is_subtype(self.parent, sub, sup)

    @cached_property
    def predicate_order(self) -> tuple[str, ...]:
        """Predicates in declaration order; a predicate's index is its bit in a model mask."""
        return tuple(self.predicates)


@dataclass(frozen=True, eq=False)
class Problem:
    name: str
    file: str
    domain_name: str
    objects: Mapping[str, str]
    init: frozenset[GroundAtom]
    goal: tuple[tuple[GroundAtom, bool], ...]
    function_values: Mapping[GroundAtom, float]
    # ADL: the goal's conjuncts that are not ground literals (quantified, disjunctive, ...)
    goal_condition: Formula | None = None


@dataclass(frozen=True, eq=False)
class Task:
    domain: Domain
    problem: Problem
    # "IPC files as they are": what loading accepted with a warning (location, message)
    warnings: tuple[tuple[SourceLocation, str], ...] = ()
    _by_type: dict[str, tuple[str, ...]] = field(default_factory=dict, repr=False)

    @property
    def adl(self) -> bool:
        return self.problem.goal_condition is not None or any(
            a.adl for a in self.domain.actions.values()
        )

    @cached_property
    def object_types(self) -> Mapping[str, str]:
        """Every object and constant with its declared type."""
        return {**self.domain.constants, **self.problem.objects}

    def objects_of_type(self, types: tuple[str, ...]) -> tuple[str, ...]:
        key = "|".join(types)
        if key not in self._by_type:
            self._by_type[key] = tuple(
                name
                for name, t in self.object_types.items()
                if any(self.domain.is_subtype(t, want) for want in types)
            )
        return self._by_type[key]

    @cached_property
    def static_predicates(self) -> frozenset[str]:
        """Predicates no action adds or deletes: their atoms never change from the initial state."""
        changed = {
            atom.predicate
            for a in self.domain.actions.values()
            for atom in (*a.all_adds, *a.all_deletes)
        }
        return frozenset(p for p in self.domain.predicates if p not in changed)
