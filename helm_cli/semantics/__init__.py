"""Semantics: progression under both execution semantics, and plan validity.

:class:`Semantics` lives here, not in ``validation``, so that the command line can offer its
choices without importing the compiled-task machinery (start-up time, issue 9).
"""

from enum import Enum


class Semantics(Enum):
    """What happens to an action whose precondition does not hold (SEMANTICS.md §1)."""

    NOOP = "noop"  # the paper's: the state stays as it is
    STRICT = "strict"  # PDDL/VAL: the plan fails at that step
