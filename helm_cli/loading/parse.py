"""The only place that calls the `pddl` parser: turns its exceptions into located HelmErrors.

`pddl` 0.5 sets ``sys.tracebacklimit = 0`` while it parses and leaves it there when the parse
fails, which would hide tracebacks of real bugs later in the same process; we restore it.
"""

from __future__ import annotations

import re
import sys
from typing import Any

from helm_cli.errors import PDDLSemanticError, PDDLSyntaxError, SourceLocation
from helm_cli.loading import sexpr

_QUOTED = re.compile(r"'([^'\s]+)'")


def _parse(parser: Any, text: str, file: str) -> Any:
    saved = getattr(sys, "tracebacklimit", None)
    try:
        return parser(text)
    except Exception as exc:  # the pddl library raises lark, pddl and plain errors alike
        raise _translate(exc, text, file) from None
    finally:
        if saved is None:
            if hasattr(sys, "tracebacklimit"):
                del sys.tracebacklimit
        else:
            sys.tracebacklimit = saved


def _translate(exc: Exception, text: str, file: str) -> PDDLSyntaxError | PDDLSemanticError:
    from lark.exceptions import UnexpectedCharacters, UnexpectedEOF, UnexpectedInput

    if isinstance(exc, UnexpectedEOF):
        lines = text.splitlines() or [""]
        location = SourceLocation(file, len(lines), len(lines[-1]) + 1)
        return PDDLSyntaxError(
            "unexpected end of file", location, "check that every '(' has a matching ')'"
        )
    if isinstance(exc, UnexpectedInput):
        line, column = getattr(exc, "line", 0), getattr(exc, "column", 0)
        location = SourceLocation(file, max(line, 0), max(column, 0))
        found = _found_text(exc, text)
        if isinstance(exc, UnexpectedCharacters):
            return PDDLSyntaxError(f"unexpected character {found!r}", location, _SYNTAX_HINT)
        return PDDLSyntaxError(f"unexpected {found!r}", location, _SYNTAX_HINT)
    message = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
    names = _QUOTED.findall(message)
    root = sexpr.SList(1, 1, 0, items=list(sexpr.read(text)))
    token = next((t for n in names if (t := sexpr.find_token(root, n)) is not None), None)
    location = SourceLocation(file, token.line, token.column) if token else SourceLocation(file)
    return PDDLSemanticError(message, location, "fix the definition named in the message")


_SYNTAX_HINT = "this is not valid PDDL here; compare with the PDDL 3.1 grammar"


def _found_text(exc: Any, text: str) -> str:
    token = getattr(exc, "token", None)
    if token is not None and str(token):
        return str(token)
    pos = getattr(exc, "pos_in_stream", None)
    if isinstance(pos, int) and 0 <= pos < len(text):
        return text[pos]
    return "input"


def parse_domain_text(text: str, file: str) -> Any:
    from pddl.parser.domain import DomainParser

    return _parse(DomainParser(), text, file)


def parse_problem_text(text: str, file: str) -> Any:
    from pddl.parser.problem import ProblemParser

    return _parse(ProblemParser(), text, file)
