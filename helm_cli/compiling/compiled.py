"""The compiled task: states are Python ints, ground actions are masks.

Atoms are interned to bit positions as they are first met (initial state, goal, then each ground
action compiled from a plan step), so validating a plan never needs the full grounding. Every
predicate keeps the mask of its interned atoms, and a set of predicates is itself a bitmask over
the domain's predicate order: projecting a state onto a model that drops ``Λ`` is one AND with
the complement of :meth:`CompiledTask.atoms_of`.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field, replace
from typing import cast

from helm_cli.compiling.formulas import FALSE, GroundEffect, Grounder, Node, conjoin
from helm_cli.compiling.masks import bits
from helm_cli.errors import PDDLSemanticError, SourceLocation
from helm_cli.loading.load import read_text
from helm_cli.loading.plans import Plan, PlanStep, check_plan, check_step, parse_line
from helm_cli.loading.task import ActionSchema, GroundAtom, Task, atom_text, formula_literals

AtomLists = tuple[tuple[int, ...], tuple[int, ...], tuple[int, ...], tuple[int, ...]]


@dataclass(frozen=True, slots=True)
class GroundAction:
    """A ground action; ``keep`` is ``~delete`` so progression is ``(s & keep) | add``."""

    schema: ActionSchema
    args: tuple[str, ...]
    pre_pos: int
    pre_neg: int
    add: int
    delete: int
    keep: int
    equalities_hold: bool
    cost: float
    pre_predicates: int  # bitmask over predicates occurring in the precondition
    # ADL only (SEMANTICS.md §7): the ground non-literal part of the precondition, and the
    # conditional effects whose condition is not certainly true after grounding
    condition: Node | None = None
    effects: tuple[GroundEffect, ...] = ()
    # the atoms of pre_pos, pre_neg, add and delete (the add wins), listed from the
    # masks by :func:`listed_atoms` when the SAT encoding first meets the action (it walks them
    # for every step of every plan it encodes; most actions never reach it)
    atoms: AtomLists | None = field(init=False, default=None, compare=False, repr=False)

    @property
    def adl(self) -> bool:
        return self.condition is not None or bool(self.effects)

    @property
    def precondition(self) -> Node:
        """The whole ground precondition as one formula (equalities folded in)."""
        if not self.equalities_hold:
            return FALSE
        return conjoin(self.pre_pos, self.pre_neg, [self.condition] if self.condition else [])

    def progress(self, state: int) -> int:
        """The successor when the action applies: conditions read in ``state``, deletes before
        adds (PDDL/VAL)."""
        add, delete = self.add, self.delete
        for effect in self.effects:
            if effect.condition.holds(state):
                add |= effect.add
                delete |= effect.delete
        return (state & ~delete) | add

    @property
    def name(self) -> str:
        return self.schema.name

    def text(self) -> str:
        return "(" + " ".join((self.schema.name, *self.args)) + ")"

    def applicable(self, state: int) -> bool:
        return (
            self.equalities_hold
            and state & self.pre_pos == self.pre_pos
            and not state & self.pre_neg
            and (self.condition is None or self.condition.holds(state))
        )


class CompiledTask:
    """Interning tables and the ground-action cache of one task."""

    def __init__(self, task: Task) -> None:
        self.task = task
        self.predicates: tuple[str, ...] = task.domain.predicate_order
        self.predicate_index = {p: i for i, p in enumerate(self.predicates)}
        self.atoms: list[GroundAtom] = []
        self.atom_index: dict[GroundAtom, int] = {}
        self._predicate_atoms = [0] * len(self.predicates)
        self.atom_predicates: list[int] = []  # each atom's predicate, as its index
        self._actions: dict[tuple[str, tuple[str, ...]], GroundAction] = {}
        # plan-file line -> its checked, compiled step (None: blank or comment) and declared cost
        self._lines: dict[str, tuple[GroundAction | None, float | None]] = {}
        self.version = 0  # bumps whenever an atom is interned: caches of atom masks key on it
        # goal atoms first, then the initial state sorted: bit positions (and so the order of
        # every listed atom) must not depend on PYTHONHASHSEED
        self.mask(a for a, _ in task.problem.goal)
        self.init = self.mask(sorted(task.problem.init))
        self.goal_pos = self.mask(a for a, positive in task.problem.goal if positive)
        self.goal_neg = self.mask(a for a, positive in task.problem.goal if not positive)
        self.goal_predicates = self.predicate_mask(a[0] for a, _ in task.problem.goal)
        self.adl = task.adl
        # some action has a non-deterministic effect (helm-cli's own FOND abstractions)
        self.fond = any(a.nondeterministic for a in task.domain.actions.values())
        self.grounder = Grounder(task, self.intern)
        self.goal_condition: Node | None = None
        condition = task.problem.goal_condition
        if condition is not None:
            self.goal_condition = self.grounder.ground(condition, {})
            self.goal_predicates |= self.predicate_mask(
                lit.atom.predicate for lit in formula_literals(condition)
            )

    @property
    def goal(self) -> Node:
        """The whole ground goal as one formula."""
        extra = [self.goal_condition] if self.goal_condition is not None else []
        return conjoin(self.goal_pos, self.goal_neg, extra)

    def goal_holds(self, state: int) -> bool:
        return (
            state & self.goal_pos == self.goal_pos
            and not state & self.goal_neg
            and (self.goal_condition is None or self.goal_condition.holds(state))
        )

    # atoms -----------------------------------------------------------------
    def intern(self, atom: GroundAtom) -> int:
        index = self.atom_index.get(atom)
        if index is None:
            index = len(self.atoms)
            self.atoms.append(atom)
            self.atom_index[atom] = index
            predicate = self.predicate_index[atom[0]]
            self.atom_predicates.append(predicate)
            self._predicate_atoms[predicate] |= 1 << index
            self.version += 1
        return index

    def mask(self, atoms: Iterable[GroundAtom]) -> int:
        result = 0
        for atom in atoms:
            result |= 1 << self.intern(atom)
        return result

    def atoms_in(self, mask: int) -> list[GroundAtom]:
        return [self.atoms[i] for i in bits(mask)]

    def atom_text(self, index: int) -> str:
        return atom_text(self.atoms[index])

    def texts(self, mask: int) -> list[str]:
        return [atom_text(a) for a in self.atoms_in(mask)]

    # predicates --------------------------------------------------------------
    def predicate_mask(self, names: Iterable[str]) -> int:
        result = 0
        for name in names:
            result |= 1 << self.predicate_index[name]
        return result

    def reads(self, actions: Iterable[GroundAction]) -> int:
        """The predicates whose hiding can change a plan's verdict: the goal's and the
        preconditions' (SEMANTICS.md §6's relevance, before it is cut to a model)."""
        mask = self.goal_predicates
        for a in actions:
            mask |= a.pre_predicates
        return mask

    def predicate_names(self, mask: int) -> tuple[str, ...]:
        return tuple(p for i, p in enumerate(self.predicates) if mask >> i & 1)

    def atoms_of(self, predicates: int) -> int:
        """The mask of every interned atom over the predicates in ``predicates``."""
        result, i = 0, 0
        while predicates:
            if predicates & 1:
                result |= self._predicate_atoms[i]
            predicates >>= 1
            i += 1
        return result

    # actions -----------------------------------------------------------------
    def ground(self, name: str, args: Sequence[str]) -> GroundAction:
        """Compile ``(name args...)``; the caller has checked name, arity and argument types."""
        key = (name, tuple(args))
        cached = self._actions.get(key)
        if cached is not None:
            return cached
        schema = self.task.domain.actions[name]
        binding = {p.name: a for p, a in zip(schema.params, args, strict=True)}

        def sub(terms: tuple[str, ...]) -> tuple[str, ...]:
            return tuple(binding.get(t, t) for t in terms)

        pre_pos = self.mask(
            (lit.atom.predicate, *sub(lit.atom.args)) for lit in schema.pre if lit.positive
        )
        pre_neg = self.mask(
            (lit.atom.predicate, *sub(lit.atom.args)) for lit in schema.pre if not lit.positive
        )
        add = self.mask((a.predicate, *sub(a.args)) for a in schema.add)
        delete = self.mask((a.predicate, *sub(a.args)) for a in schema.delete)
        equalities_hold = all(
            (binding.get(e.left, e.left) == binding.get(e.right, e.right)) == e.positive
            for e in schema.equalities
        )
        action = GroundAction(
            schema=schema,
            args=key[1],
            pre_pos=pre_pos,
            pre_neg=pre_neg,
            add=add,
            delete=delete,
            keep=~delete,
            equalities_hold=equalities_hold,
            cost=self._cost(schema, sub),
            pre_predicates=self.predicate_mask(lit.atom.predicate for lit in schema.pre),
        )
        if schema.adl:
            action = self._ground_adl(action, binding)
        self._actions[key] = action
        return action

    def _ground_adl(self, action: GroundAction, binding: dict[str, str]) -> GroundAction:
        """The formula part of an ADL action: quantifiers expand over this step's objects."""
        schema = action.schema
        condition = None
        if schema.condition is not None:
            condition = self.grounder.ground(schema.condition, binding)
        add, delete = action.add, action.delete
        effects: list[GroundEffect] = []
        for effect in schema.effects:
            for extra in self.grounder.objects(effect.variables):
                inner = {**binding, **extra}
                node = (
                    self.grounder.ground(effect.condition, inner)
                    if effect.condition is not None
                    else conjoin(0, 0, [])
                )
                if node.is_false:
                    continue
                e_add = self.mask(
                    (a.predicate, *(inner.get(t, t) for t in a.args)) for a in effect.add
                )
                e_del = self.mask(
                    (a.predicate, *(inner.get(t, t) for t in a.args)) for a in effect.delete
                )
                if node.is_true:
                    add, delete = add | e_add, delete | e_del
                else:
                    effects.append(GroundEffect(node, e_add, e_del))
        literals = [
            lit for f in (schema.condition,) if f is not None for lit in formula_literals(f)
        ]
        literals += [
            lit
            for e in schema.effects
            if e.condition is not None
            for lit in formula_literals(e.condition)
        ]
        pre_predicates = action.pre_predicates | self.predicate_mask(
            lit.atom.predicate for lit in literals
        )
        if condition is not None and condition.is_true:
            condition = None
        return replace(
            action,
            add=add,
            delete=delete,
            keep=~delete,
            condition=condition,
            effects=tuple(effects),
            pre_predicates=pre_predicates,
        )

    def _cost(
        self, schema: ActionSchema, sub: Callable[[tuple[str, ...]], tuple[str, ...]]
    ) -> float:
        if not self.task.domain.uses_action_costs:
            return 1.0
        term = schema.cost
        if term is None:
            return 0.0
        if term.constant is not None:
            return term.constant
        assert term.function is not None
        key = (term.function, *sub(term.args))
        value = self.task.problem.function_values.get(key)
        if value is None:
            raise PDDLSemanticError(
                f"action cost {atom_text(key)} of '{schema.name}' has no value in the problem",
                SourceLocation(self.task.problem.file),
                f"add (= {atom_text(key)} N) to the problem's :init",
            )
        return value

    def unmet(self, action: GroundAction, state: int) -> list[tuple[GroundAtom, bool]]:
        """Precondition literals of ``action`` that do not hold in ``state``: (atom, polarity)."""
        missing = [(a, True) for a in self.atoms_in(action.pre_pos & ~state)]
        missing += [(a, False) for a in self.atoms_in(action.pre_neg & state)]
        return missing

    def unmet_equalities(self, action: GroundAction) -> list[str]:
        binding = {p.name: a for p, a in zip(action.schema.params, action.args, strict=True)}
        out = []
        for e in action.schema.equalities:
            left, right = binding.get(e.left, e.left), binding.get(e.right, e.right)
            if (left == right) != e.positive:
                out.append(
                    ("" if e.positive else "(not ")
                    + f"(= {left} {right})"
                    + ("" if e.positive else ")")
                )
        return out


def compile_plan(compiled: CompiledTask, plan: Plan) -> tuple[GroundAction, ...]:
    """Check ``plan`` against the task and compile its steps (each distinct action once)."""
    check_plan(compiled.task, plan)
    return tuple(compiled.ground(step.name, step.args) for step in plan.steps)


def compile_plan_text(
    compiled: CompiledTask, text: str, file: str
) -> tuple[tuple[GroundAction, ...], float | None]:
    """:func:`compile_plan` of a plan file's text, and its declared cost, memoised per line.

    Plans of one task share most of their lines (copies, foils that drop or swap steps), and a
    line's step, once checked against the task, is the same ground action wherever it occurs:
    only new lines are parsed, checked and compiled. Errors are those of
    :func:`parse_plan_text` then :func:`check_plan`: every line's format first, then each new
    step in order (a line already seen was valid there and is valid here).
    """
    memo = compiled._lines
    lines = text.splitlines()
    hits = list(map(memo.get, lines))
    if None not in hits:  # every line seen before: the usual case after the first plan
        known = cast("list[tuple[GroundAction | None, float | None]]", hits)
        costs = [cost for _, cost in known if cost is not None]
        steps = tuple([action for action, _ in known if action is not None])
        return steps, (costs[-1] if costs else None)
    actions: list[GroundAction | None] = []
    new: list[tuple[int, str, PlanStep, float | None]] = []
    declared: float | None = None
    for number, (raw, hit) in enumerate(zip(lines, hits, strict=True), start=1):
        if hit is None:
            step, cost = parse_line(raw, number, file)
            if step is None:
                memo[raw] = (None, cost)
            else:
                new.append((len(actions), raw, step, cost))
                actions.append(None)
        else:
            action, cost = hit
            if action is not None:
                actions.append(action)
        if cost is not None:
            declared = cost
    for position, raw, step, cost in new:
        check_step(compiled.task, file, step, position + 1)
        action = actions[position] = compiled.ground(step.name, step.args)
        memo[raw] = (action, cost)
    return tuple(a for a in actions if a is not None), declared


def compile_plan_file(
    compiled: CompiledTask, path: str
) -> tuple[tuple[GroundAction, ...], float | None]:
    """Read, check and compile the plan in ``path``: its ground actions and declared cost."""
    return compile_plan_text(compiled, read_text(path, "plan"), path)


def listed_atoms(action: GroundAction) -> AtomLists:
    """``action.atoms``, listed on first use (a cache of what the masks say)."""
    listed = action.atoms
    if listed is None:
        listed = (
            tuple(bits(action.pre_pos)),
            tuple(bits(action.pre_neg)),
            tuple(bits(action.add)),
            tuple(bits(action.delete & ~action.add)),
        )
        object.__setattr__(action, "atoms", listed)
    return listed
