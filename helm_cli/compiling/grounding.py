"""Full grounding: every ground action reachable under the delete relaxation.

Plan validation never needs this (actions compile on demand from plan steps); planning, foil
generation and grounded statistics do. The route is our own, because unified-planning's
grounder fails on several IPC problems and the Fast Downward translator is GPL: a fixpoint of
relaxed reachability with semi-naive evaluation (an action is only re-joined from a precondition
atom that became reachable in the previous round), joins ordered static-first and through
per-argument indexes, and static negative preconditions and equality decided during the join.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Iterator
from dataclasses import dataclass

from helm_cli.compiling.compiled import CompiledTask, GroundAction
from helm_cli.compiling.formulas import Node
from helm_cli.loading.task import ActionSchema, AtomSchema, GroundAtom, Task

Binding = dict[str, str]


class _Facts:
    """Reachable atoms by predicate, indexed by (argument position, object)."""

    def __init__(self) -> None:
        self.by_predicate: dict[str, set[tuple[str, ...]]] = defaultdict(set)
        self.index: dict[tuple[str, int, str], list[tuple[str, ...]]] = defaultdict(list)

    def add(self, atom: GroundAtom) -> bool:
        predicate, args = atom[0], atom[1:]
        known = self.by_predicate[predicate]
        if args in known:
            return False
        known.add(args)
        for position, obj in enumerate(args):
            self.index[(predicate, position, obj)].append(args)
        return True

    def matches(self, atom: AtomSchema, binding: Binding) -> Iterator[tuple[str, ...]]:
        bound = [
            (i, binding.get(t, t))
            for i, t in enumerate(atom.args)
            if not t.startswith("?") or t in binding
        ]
        if not bound:
            yield from list(self.by_predicate.get(atom.predicate, ()))
            return
        buckets = [self.index.get((atom.predicate, i, v), []) for i, v in bound]
        smallest = min(buckets, key=len)
        for args in list(smallest):
            if all(args[i] == v for i, v in bound):
                yield args


@dataclass(frozen=True)
class Grounding:
    actions: tuple[GroundAction, ...]
    reachable_atoms: frozenset[GroundAtom]
    rounds: int


def _ordered(schema: ActionSchema, static: frozenset[str]) -> list[AtomSchema]:
    positive = [lit.atom for lit in schema.pre if lit.positive]
    return sorted(positive, key=lambda a: (a.predicate not in static, -len(a.args)))


def _extend(
    binding: Binding, atom: AtomSchema, args: tuple[str, ...], typed: dict[str, frozenset[str]]
) -> Binding | None:
    """``binding`` extended so that ``atom`` reads ``args``; parameter types are enforced here
    because predicates are often declared over a supertype of the action's parameters."""
    out = dict(binding)
    for term, value in zip(atom.args, args, strict=True):
        if term.startswith("?"):
            if out.setdefault(term, value) != value or value not in typed[term]:
                return None
        elif term != value:
            return None
    return out


class _Grounder:
    def __init__(self, task: Task) -> None:
        self.task = task
        self.static = task.static_predicates
        self.init = task.problem.init
        self.facts = _Facts()
        self.typed: dict[str, dict[str, frozenset[str]]] = {
            schema.name: {p.name: frozenset(task.objects_of_type(p.types)) for p in schema.params}
            for schema in task.domain.actions.values()
        }

    def consistent(self, schema: ActionSchema, binding: Binding) -> bool:
        for eq in schema.equalities:
            left, right = binding.get(eq.left, eq.left), binding.get(eq.right, eq.right)
            if left.startswith("?") or right.startswith("?"):
                continue
            if (left == right) != eq.positive:
                return False
        for lit in schema.pre:
            if not lit.positive and lit.atom.predicate in self.static:
                args = tuple(binding.get(t, t) for t in lit.atom.args)
                if (
                    not any(a.startswith("?") for a in args)
                    and (lit.atom.predicate, *args) in self.init
                ):
                    return False
        return True

    def bindings(
        self, schema: ActionSchema, atoms: list[AtomSchema], binding: Binding
    ) -> Iterator[Binding]:
        if not self.consistent(schema, binding):
            return
        if not atoms:
            yield from self.free(schema, binding)
            return
        first, rest = atoms[0], atoms[1:]
        for args in self.facts.matches(first, binding):
            extended = _extend(binding, first, args, self.typed[schema.name])
            if extended is not None:
                yield from self.bindings(schema, rest, extended)

    def free(self, schema: ActionSchema, binding: Binding) -> Iterator[Binding]:
        """Parameters no positive precondition binds range over their type's objects."""
        for param in schema.params:
            if param.name not in binding:
                for obj in self.task.objects_of_type(param.types):
                    yield from self.free(schema, {**binding, param.name: obj})
                return
        if self.consistent(schema, binding):
            yield binding

    def run(self, compiled: CompiledTask) -> Grounding:
        delta = set(self.init)
        for atom in self.init:
            self.facts.add(atom)
        seen: dict[tuple[str, tuple[str, ...]], GroundAction] = {}
        rounds = 0
        first = True
        while first or delta:  # the first round runs even when the initial state is empty
            rounds += 1
            new_atoms: set[GroundAtom] = set()
            delta_by_pred: dict[str, list[GroundAtom]] = defaultdict(list)
            for atom in delta:
                delta_by_pred[atom[0]].append(atom)
            reached = compiled.mask(
                (p, *args) for p, known in self.facts.by_predicate.items() for args in known
            )
            for schema in self.task.domain.actions.values():
                atoms = _ordered(schema, self.static)
                if schema.adl:
                    self._adl_round(schema, atoms, compiled, reached, seen, new_atoms)
                    continue
                for binding in self._seeded(schema, atoms, delta_by_pred, first):
                    args = tuple(binding[p.name] for p in schema.params)
                    key = (schema.name, args)
                    if key in seen:
                        continue
                    seen[key] = compiled.ground(schema.name, args)
                    for add in schema.add:
                        ground = (add.predicate, *(binding.get(t, t) for t in add.args))
                        if (
                            ground not in self.facts.by_predicate[add.predicate]
                            and ground not in new_atoms
                        ):
                            new_atoms.add(ground)
            for atom in new_atoms:
                self.facts.add(atom)
            delta = new_atoms
            first = False
        reachable = frozenset(
            (p, *args) for p, known in self.facts.by_predicate.items() for args in known
        )
        return Grounding(tuple(seen.values()), reachable, rounds)

    def _adl_round(
        self,
        schema: ActionSchema,
        atoms: list[AtomSchema],
        compiled: CompiledTask,
        reached: int,
        seen: dict[tuple[str, tuple[str, ...]], GroundAction],
        new_atoms: set[GroundAtom],
    ) -> None:
        """ADL actions, each round in full (not semi-naive): a sound over-approximation where a
        negative literal is always satisfiable and a positive one needs a reached atom; an
        effect adds its atoms once its condition is relaxed-satisfiable."""
        for binding in self.bindings(schema, atoms, {}):
            args = tuple(binding[p.name] for p in schema.params)
            action = compiled.ground(schema.name, args)
            if action.condition is not None and not relaxed(action.condition, reached):
                continue
            seen.setdefault((schema.name, args), action)
            adds = action.add
            for effect in action.effects:
                if relaxed(effect.condition, reached):
                    adds |= effect.add
            for atom in compiled.atoms_in(adds & ~reached):
                if atom not in self.facts.by_predicate[atom[0]]:
                    new_atoms.add(atom)

    def _seeded(
        self,
        schema: ActionSchema,
        atoms: list[AtomSchema],
        delta: dict[str, list[GroundAtom]],
        first: bool,
    ) -> Iterator[Binding]:
        """Semi-naive: after the first round, one precondition atom must match a new fact."""
        if first:
            yield from self.bindings(schema, atoms, {})
            return
        for i, atom in enumerate(atoms):
            for fact in delta.get(atom.predicate, ()):
                seed = _extend({}, atom, fact[1:], self.typed[schema.name])
                if seed is not None:
                    yield from self.bindings(schema, atoms[:i] + atoms[i + 1 :], seed)


def relaxed(node: Node, reached: int) -> bool:
    """The delete relaxation of a ground formula: negative literals hold, positive ones when
    their atom has been reached."""
    if node.conjunction:
        return node.pos & reached == node.pos and all(relaxed(c, reached) for c in node.children)
    return (
        bool(node.pos & reached)
        or bool(node.neg)
        or any(relaxed(c, reached) for c in node.children)
    )


def ground_all(compiled: CompiledTask) -> Grounding:
    """Every relaxed-reachable ground action, compiled to masks, in discovery order."""
    return _Grounder(compiled.task).run(compiled)
