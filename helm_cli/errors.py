"""Errors that library code raises and only the CLI turns into messages and exit codes.

Every error carries where it happened (file, line, column when the source allows it) and a hint,
so that the CLI can print ``error: FILE:LINE:COL: message`` followed by the hint, and a user never
has to read a traceback to fix their input.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class SourceLocation:
    """A position in an input file; ``line`` and ``column`` are 1-based, 0 when unknown."""

    file: str
    line: int = 0
    column: int = 0

    def __str__(self) -> str:
        if self.line and self.column:
            return f"{self.file}:{self.line}:{self.column}"
        if self.line:
            return f"{self.file}:{self.line}"
        return self.file


class HelmError(Exception):
    """Base of every error that means "the input is wrong", as opposed to a bug in helm-cli."""

    kind = "error"

    def __init__(
        self, message: str, location: SourceLocation | None = None, hint: str | None = None
    ) -> None:
        super().__init__(message)
        self.message = message
        self.location = location
        self.hint = hint

    def __str__(self) -> str:
        where = f"{self.location}: " if self.location else ""
        return f"{where}{self.message}"


class PDDLSyntaxError(HelmError):
    """The text is not PDDL the parser understands."""

    kind = "syntax"


class PDDLSemanticError(HelmError):
    """The PDDL parses but is inconsistent: undeclared names, arities, types, duplicates."""

    kind = "semantic"


class UnsupportedError(HelmError):
    """A PDDL feature helm-cli does not implement; refusing beats silently misbehaving."""

    kind = "unsupported"


class PlanFormatError(HelmError):
    """A plan file that does not name ground actions of the task."""

    kind = "plan"


class OptionError(HelmError):
    """A command-line value (predicates, lattice, cost file, ...) that does not fit the task."""

    kind = "option"


class PDDLWarning(UserWarning):
    """Input helm-cli accepts as Fast Downward and VAL do, though the PDDL texts forbid it; the
    CLI prints ``warning: FILE:LINE:COL: message`` on stderr (never on a --json stdout)."""

    def __init__(self, message: str, location: SourceLocation) -> None:
        super().__init__(message)
        self.message = message
        self.location = location

    def __str__(self) -> str:
        return f"{self.location}: {self.message}"


def locate(text: str, file: str, needle: str) -> SourceLocation:
    """The first place ``needle`` occurs in ``text`` (TOML and YAML parsers give no positions)."""
    for number, line in enumerate(text.splitlines(), start=1):
        column = line.find(needle)
        if column >= 0:
            return SourceLocation(file, number, column + 1)
    return SourceLocation(file)


def excerpt(text: str, limit: int = 60) -> str:
    """``text`` cut to ``limit`` characters, saying how much was left out: a quoted 5 MB line
    must not flood the terminal."""
    if len(text) <= limit:
        return text
    return f"{text[:limit]}... ({len(text) - limit:,} more characters)"
