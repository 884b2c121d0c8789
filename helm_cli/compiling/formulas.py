"""Ground ADL formulas and conditional effects, compiled to masks over the bitmask states.

A ground formula is in negation normal form, as alternating nodes: a conjunction holds when every
atom of ``pos`` is true, every atom of ``neg`` false and every child (a disjunction) holds; a
disjunction when some atom of ``pos`` is true, some of ``neg`` false or some child (a conjunction)
holds. Equality is decided while grounding, quantifiers expand over the objects of their types
(SEMANTICS.md §7), and constants fold away, so a STRIPS-like part of a formula is one mask test.
Grounding happens when a ground action is first compiled (per plan step, lazily).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass
from itertools import product

from helm_cli.compiling.masks import bits
from helm_cli.loading.task import (
    AtomFormula,
    Formula,
    ImplyFormula,
    JunctionFormula,
    NotFormula,
    Task,
    TypedName,
)


@dataclass(frozen=True, slots=True)
class Node:
    conjunction: bool
    pos: int
    neg: int
    children: tuple[Node, ...]

    def holds(self, state: int) -> bool:
        if self.conjunction:
            return (
                state & self.pos == self.pos
                and not state & self.neg
                and all(c.holds(state) for c in self.children)
            )
        return (
            bool(state & self.pos)
            or bool(self.neg & ~state)
            or any(c.holds(state) for c in self.children)
        )

    def negated(self) -> Node:
        return Node(
            not self.conjunction, self.neg, self.pos, tuple(c.negated() for c in self.children)
        )

    def atoms(self) -> int:
        mask = self.pos | self.neg
        for c in self.children:
            mask |= c.atoms()
        return mask

    @property
    def is_true(self) -> bool:
        return self.conjunction and not (self.pos or self.neg or self.children)

    @property
    def is_false(self) -> bool:
        return not self.conjunction and not (self.pos or self.neg or self.children)

    def kleene(self, true: int, false: int) -> bool | None:
        """Three-valued (Kleene) value given certainly-true and certainly-false atoms: sound
        when it answers, but its None may hide a tautology (SEMANTICS.md §7)."""
        if self.conjunction:
            if self.pos & false or self.neg & true:
                return False
            unknown = bool(self.pos & ~true or self.neg & ~false)
            for c in self.children:
                value = c.kleene(true, false)
                if value is False:
                    return False
                if value is None:
                    unknown = True
            return None if unknown else True
        if self.pos & true or self.neg & false:
            return True
        unknown = bool(self.pos & ~false or self.neg & ~true)
        for c in self.children:
            value = c.kleene(true, false)
            if value is True:
                return True
            if value is None:
                unknown = True
        return None if unknown else False


TRUE = Node(True, 0, 0, ())
FALSE = Node(False, 0, 0, ())


def _conj(pos: int, neg: int, children: list[Node]) -> Node:
    """A conjunction, folded: constants vanish, a child conjunction merges in."""
    kids: list[Node] = []
    for c in children:
        if c.is_true:
            continue
        if c.is_false:
            return FALSE
        if c.conjunction:
            pos, neg = pos | c.pos, neg | c.neg
            kids.extend(c.children)
        elif not c.children and bin(c.pos | c.neg).count("1") == 1:
            pos, neg = pos | c.pos, neg | c.neg  # a one-literal disjunction is that literal
        else:
            kids.append(c)
    if pos & neg:
        return FALSE
    kids = list(dict.fromkeys(kids))
    if not (pos or neg) and len(kids) == 1:
        return kids[0]
    return Node(True, pos, neg, tuple(kids))


def _disj(pos: int, neg: int, children: list[Node]) -> Node:
    kids: list[Node] = []
    for c in children:
        if c.is_false:
            continue
        if c.is_true:
            return TRUE
        if not c.conjunction:
            pos, neg = pos | c.pos, neg | c.neg
            kids.extend(c.children)
        elif not c.children and bin(c.pos | c.neg).count("1") == 1:
            pos, neg = pos | c.pos, neg | c.neg
        else:
            kids.append(c)
    if pos & neg:
        return TRUE  # (or p (not p)): a tautology, whatever p is
    kids = list(dict.fromkeys(kids))
    if not (pos or neg) and len(kids) == 1:
        return kids[0]
    return Node(False, pos, neg, tuple(kids))


def conjoin(pos: int, neg: int, children: list[Node]) -> Node:
    return _conj(pos, neg, children)


class Grounder:
    """Grounds lifted formulas of one task; ``bit`` interns an atom and gives its position."""

    def __init__(self, task: Task, bit: Callable[[tuple[str, ...]], int]) -> None:
        self.task = task
        self.bit = bit

    def objects(self, variables: tuple[TypedName, ...]) -> Iterator[dict[str, str]]:
        pools = [self.task.objects_of_type(v.types) for v in variables]
        for values in product(*pools):
            yield {v.name: o for v, o in zip(variables, values, strict=True)}

    def ground(self, formula: Formula, binding: dict[str, str], positive: bool = True) -> Node:
        if isinstance(formula, AtomFormula):
            args = tuple(binding.get(a, a) for a in formula.atom.args)
            if formula.equality:
                return TRUE if (args[0] == args[1]) == positive else FALSE
            mask = 1 << self.bit((formula.atom.predicate, *args))
            return Node(True, mask, 0, ()) if positive else Node(True, 0, mask, ())
        if isinstance(formula, NotFormula):
            return self.ground(formula.argument, binding, not positive)
        if isinstance(formula, JunctionFormula):
            parts = [self.ground(f, binding, positive) for f in formula.operands]
            return _conj(0, 0, parts) if formula.conjunction == positive else _disj(0, 0, parts)
        if isinstance(formula, ImplyFormula):  # (imply a b) = (or (not a) b)
            left = self.ground(formula.left, binding, not positive)
            right = self.ground(formula.right, binding, positive)
            return _disj(0, 0, [left, right]) if positive else _conj(0, 0, [left, right])
        parts = [
            self.ground(formula.body, {**binding, **extra}, positive)
            for extra in self.objects(formula.variables)
        ]
        return _conj(0, 0, parts) if formula.universal == positive else _disj(0, 0, parts)


def text(node: Node, atom_text: Callable[[int], str]) -> str:
    """The ground formula as PDDL (atoms in bit order)."""
    parts = [atom_text(i) for i in bits(node.pos)]
    parts += [f"(not {atom_text(i)})" for i in bits(node.neg)]
    parts += [text(c, atom_text) for c in node.children]
    if len(parts) == 1:
        return parts[0]
    if not parts:
        return "(and)" if node.conjunction else "(or)"
    return ("(and " if node.conjunction else "(or ") + " ".join(parts) + ")"


def failed_parts(node: Node, state: int, atom_text: Callable[[int], str]) -> list[str]:
    """VAL-style detail of a conjunction that does not hold: its unmet literals, and each
    disjunction none of whose parts holds, with the ground atoms involved."""
    if not node.conjunction:
        return [] if node.holds(state) else [text(node, atom_text)]
    out = [atom_text(i) for i in bits(node.pos & ~state)]
    out += [f"(not {atom_text(i)})" for i in bits(node.neg & state)]
    out += [text(c, atom_text) for c in node.children if not c.holds(state)]
    return out


@dataclass(frozen=True, slots=True)
class GroundEffect:
    """A ground conditional effect ``(condition, add, delete)``."""

    condition: Node
    add: int
    delete: int
