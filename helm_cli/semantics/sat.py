"""SAT encoding of "some resolution of the uncertain steps reaches the goal" (noop semantics).

One variable per uncertain step that can fire, and one per atom value that a step makes depend on
earlier choices; atoms whose value is still a constant are folded away, so the formula is linear
in the plan's length and usually tiny. Literal ``TRUE`` (variable 1, asserted) and its negation
stand for constants.
"""

from __future__ import annotations

from collections.abc import Sequence

from helm_cli.compiling.compiled import bits

TRUE, FALSE = 1, -1

# (equalities hold, visible pre+, visible pre-, visible add, visible delete, uncertain)
EncodedStep = tuple[bool, int, int, int, int, bool]


class Encoder:
    """Atom values as literals. Constants live in two bitmasks and are updated with integer
    operations (most steps of a long plan touch only constants, or set atoms to constants);
    only atoms whose value depends on a choice get a literal in ``values``."""

    def __init__(self, init: int) -> None:
        self.true = init  # atoms constantly true
        self.variable = 0  # atoms whose value is the literal in ``values``
        self.values: dict[int, int] = {}
        self.clauses: list[list[int]] = [[TRUE]]
        self.top = 1

    def new(self) -> int:
        self.top += 1
        return self.top

    def value(self, atom: int) -> int:
        if self.variable >> atom & 1:
            return self.values[atom]
        return TRUE if self.true >> atom & 1 else FALSE

    def conjunction(self, literals: list[int]) -> int:
        literals = list(dict.fromkeys(literals))
        if not literals:
            return TRUE
        if len(literals) == 1:
            return literals[0]
        p = self.new()
        self.clauses.extend([-p, lit] for lit in literals)
        self.clauses.append([p, *(-lit for lit in literals)])
        return p

    def step(self, step: EncodedStep) -> None:
        possible, pre_pos, pre_neg, add, delete, uncertain = step
        if not possible:
            return
        variable, true, values = self.variable, self.true, self.values
        constant_false = ~(variable | true)
        if pre_pos & constant_false or pre_neg & ~variable & true:
            return  # certainly inapplicable
        applicable = self.conjunction(
            [values[x] for x in bits(pre_pos & variable)]
            + [-values[x] for x in bits(pre_neg & variable)]
        )
        fired = applicable
        if uncertain:
            fired = self.new()
            if applicable != TRUE:
                self.clauses.append([-fired, applicable])
        self.effects(fired, add, delete)

    def effects(self, fired: int, add: int, delete: int) -> None:
        """The atoms a step writes, when it fires exactly when literal ``fired`` is true."""
        variable, true, values = self.variable, self.true, self.values
        delete &= ~add
        if fired == TRUE:  # deterministic: constants, in bulk
            self.true = (true & ~delete) | add
            self.variable = variable & ~(add | delete)
            return
        clauses = self.clauses
        for x in bits(add & ~true | add & variable):  # constantly true atoms stay true
            if variable >> x & 1:
                old = values[x]
                y = self.new()
                clauses += [[-y, fired, old], [-fired, y], [-old, y]]
                values[x] = y
            else:  # constantly false: true exactly when the step fired
                values[x] = fired
        for x in bits(delete & (true | variable)):  # constantly false atoms stay false
            if variable >> x & 1:
                old = values[x]
                y = self.new()
                clauses += [[-y, old], [-y, -fired], [-old, fired, y]]
                values[x] = y
            else:
                values[x] = -fired
        changed = (add & ~true | add & variable) | (delete & (true | variable))
        self.variable = variable | changed
        self.true = true & ~changed


def encode_and_solve(
    steps: Sequence[EncodedStep], init: int, goal_pos: int, goal_neg: int, conflict_budget: int
) -> bool | None:
    """True: some execution reaches the goal; False: none does; None: budget exhausted."""
    from pysat.solvers import Solver

    encoder = Encoder(init)
    for step in steps:
        encoder.step(step)
    goal = [encoder.value(x) for x in bits(goal_pos)] + [-encoder.value(x) for x in bits(goal_neg)]
    if FALSE in goal:
        return False
    encoder.clauses.extend([lit] for lit in goal if lit != TRUE)
    with Solver(name="minisat22", bootstrap_with=encoder.clauses) as solver:
        if conflict_budget > 0:
            solver.conf_budget(conflict_budget)
            answer = solver.solve_limited()
        else:
            answer = solver.solve()
    return None if answer is None else bool(answer)
