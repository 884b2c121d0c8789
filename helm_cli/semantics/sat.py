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


class _Encoder:
    def __init__(self, init: int) -> None:
        self.init = init
        self.values: dict[int, int] = {}
        self.clauses: list[list[int]] = [[TRUE]]
        self.top = 1

    def new(self) -> int:
        self.top += 1
        return self.top

    def value(self, atom: int) -> int:
        found = self.values.get(atom)
        if found is not None:
            return found
        return TRUE if self.init >> atom & 1 else FALSE

    def conjunction(self, literals: list[int]) -> int:
        if FALSE in literals:
            return FALSE
        literals = [lit for lit in dict.fromkeys(literals) if lit != TRUE]
        if not literals:
            return TRUE
        if len(literals) == 1:
            return literals[0]
        p = self.new()
        self.clauses.extend([-p, lit] for lit in literals)
        self.clauses.append([p, *(-lit for lit in literals)])
        return p

    def step(self, step: EncodedStep) -> None:
        equalities_hold, pre_pos, pre_neg, add, delete, uncertain = step
        if not equalities_hold:
            return
        applicable = self.conjunction(
            [self.value(x) for x in bits(pre_pos)] + [-self.value(x) for x in bits(pre_neg)]
        )
        if applicable == FALSE:
            return
        fired = applicable
        if uncertain:
            fired = self.new()
            if applicable != TRUE:
                self.clauses.append([-fired, applicable])
        for x in bits(add):
            old = self.value(x)
            if old == TRUE or fired == TRUE:
                self.values[x] = TRUE
            elif old == FALSE:
                self.values[x] = fired
            else:
                y = self.new()
                self.clauses += [[-y, fired, old], [-fired, y], [-old, y]]
                self.values[x] = y
        for x in bits(delete & ~add):
            old = self.value(x)
            if old == FALSE or fired == TRUE:
                self.values[x] = FALSE
            elif old == TRUE:
                self.values[x] = -fired
            else:
                y = self.new()
                self.clauses += [[-y, old], [-y, -fired], [-old, fired, y]]
                self.values[x] = y


def encode_and_solve(
    steps: Sequence[EncodedStep], init: int, goal_pos: int, goal_neg: int, conflict_budget: int
) -> bool | None:
    """True: some execution reaches the goal; False: none does; None: budget exhausted."""
    from pysat.solvers import Solver

    encoder = _Encoder(init)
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
