"""The only place that calls the `pddl` parser: turns its exceptions into located HelmErrors.

The parser is the ``Lark`` object `pddl`'s ``DomainParser``/``ProblemParser`` would build, with
their transformers, made once per process and read from the grammar cache
(``grammar_cache.py``) instead of compiling the grammar each time. We call it directly rather
than through `pddl`'s ``__call__``, which sets ``sys.tracebacklimit = 0`` and leaves it there when
the parse fails (hiding tracebacks of real bugs later in the process); the limit is restored
here all the same.

Lark reports where parsing stopped and which terminals it wanted; we name the whole offending
symbol, say what was expected in PDDL words, and add what the positioned reader knows about
unbalanced parentheses, which is the most common cause.
"""

from __future__ import annotations

import re
import sys
from typing import Any

from helm_cli.errors import PDDLSemanticError, PDDLSyntaxError, SourceLocation, excerpt
from helm_cli.loading import sexpr
from helm_cli.loading.grammar_cache import build_lark

_QUOTED = re.compile(r"'([^'\s]+)'")
_REQUIREMENT = re.compile(r"(:[a-z][a-z-]*)")
_SYNTAX_HINT = "this is not valid PDDL here; compare with the PDDL 3.1 grammar"
_END = {"$END", "<END-OF-FILE>", "<EOF>"}
_WORDS = {"NAME": "a name", "NUMBER": "a number"}
_MAX_EXPECTED = 6


def _parse(parser: Any, text: str, file: str) -> Any:
    saved = getattr(sys, "tracebacklimit", None)
    try:
        return parser.parse(text)
    except Exception as exc:  # the pddl library raises lark, pddl and plain errors alike
        # a failed parse can leave the transformer's state half-set: never reuse that parser
        _PARSERS.pop(parser.options.start[0], None)
        raise _translate(exc, text, file, parser) from None
    finally:
        if saved is None:
            if hasattr(sys, "tracebacklimit"):
                del sys.tracebacklimit
        else:
            sys.tracebacklimit = saved


def _translate(
    exc: Exception, text: str, file: str, parser: Any = None
) -> PDDLSyntaxError | PDDLSemanticError:
    from lark.exceptions import UnexpectedInput

    if isinstance(exc, UnexpectedInput):
        return _syntax_error(exc, text, file, _terminal_texts(parser))
    message = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
    roots = sexpr.read(text)
    requirement = _missing_requirement(exc, message)
    if requirement is not None:
        define = roots[0] if roots else None
        where = (define.section(":requirements") or define) if define else None
        location = SourceLocation(file, where.line, where.column) if where else SourceLocation(file)
        return PDDLSemanticError(
            f"missing requirement '{requirement}'",
            location,
            f"add {requirement} to (:requirements ...)",
        )
    names = _QUOTED.findall(message)
    root = sexpr.SList(1, 1, 0, items=list(roots))
    token = next((t for n in names if (t := sexpr.find_token(root, n)) is not None), None)
    location = SourceLocation(file, token.line, token.column) if token else SourceLocation(file)
    return PDDLSemanticError(message, location, "fix the definition named in the message")


def _missing_requirement(exc: Exception, message: str) -> str | None:
    """The requirement named by `pddl`'s "missing requirement" errors, which come in two forms."""
    from pddl.exceptions import PDDLMissingRequirementError

    lowered = message.lower()
    if isinstance(exc, PDDLMissingRequirementError):
        match = _REQUIREMENT.search(lowered)
        return match.group(1) if match else None
    if "requirement is not specified" in lowered:
        if lowered.startswith("action costs"):
            return ":action-costs"
        if lowered.startswith("typing"):
            return ":typing"
    return None


def _syntax_error(exc: Any, text: str, file: str, terminals: dict[str, str]) -> PDDLSyntaxError:
    balance = sexpr.paren_balance(text)
    counted = _balance_note(balance)
    token = getattr(exc, "token", None)
    if getattr(token, "type", None) in _END or getattr(exc, "line", 0) in (0, -1):
        return _end_of_file(text, file, counted)
    line, column = int(exc.line), int(exc.column)
    symbol = sexpr.token_at(text, line, column)
    found = excerpt(symbol.text if symbol else _found_text(exc, text))
    if symbol is not None:
        line, column = symbol.line, symbol.column
    location = SourceLocation(file, line, column)
    expected = _expected(exc, terminals)
    if expected == ["end of file"]:
        return PDDLSyntaxError(
            f"unexpected '{found}' after the end of the (define ...) block{counted}",
            location,
            "a file holds one (define ...); remove what follows it, "
            "or the extra ')' that closes it early",
        )
    if found.startswith(":") and "':strips'" in expected:
        return PDDLSyntaxError(
            f"unknown requirement '{found}'",
            location,
            "helm-cli supports :strips, :typing, :negative-preconditions, :equality and "
            ":action-costs",
        )
    return PDDLSyntaxError(
        f"unexpected '{found}'{counted}",
        location,
        f"expected {_or_list(expected)} here" if expected else _SYNTAX_HINT,
    )


def _end_of_file(text: str, file: str, counted: str) -> PDDLSyntaxError:
    node = sexpr.unclosed(sexpr.read(text))
    if node is not None:
        return PDDLSyntaxError(
            f"'{_describe(node)}' is never closed{counted}",
            SourceLocation(file, node.line, node.column),
            "a ')' is missing somewhere inside it",
        )
    lines = text.splitlines() or [""]
    return PDDLSyntaxError(
        "unexpected end of file",
        SourceLocation(file, len(lines), len(lines[-1]) + 1),
        "the file ends in the middle of a definition",
    )


def _describe(node: sexpr.SList) -> str:
    words = [item.text for item in node.items[:2] if isinstance(item, sexpr.Token)]
    if len(words) == 2 and not words[0].startswith(":"):
        words = words[:1]
    return "(" + " ".join(words)


def _balance_note(balance: int) -> str:
    if balance > 0:
        return f" (the file has {balance} more '(' than ')')"
    if balance < 0:
        return f" (the file has {-balance} more ')' than '(')"
    return ""


def _terminal_texts(parser: Any) -> dict[str, str]:
    """Terminal name → how to print it, from the `pddl` parser's Lark grammar."""
    texts: dict[str, str] = {}
    for terminal in getattr(parser, "terminals", ()) or ():
        pattern = getattr(terminal, "pattern", None)
        if pattern is not None and getattr(pattern, "type", None) == "str":
            texts[str(terminal.name)] = f"'{pattern.value}'"
    return texts


def _expected(exc: Any, terminals: dict[str, str]) -> list[str]:
    names = getattr(exc, "expected", None) or getattr(exc, "allowed", None) or ()
    words: set[str] = set()
    for name in names:
        name = str(name)
        if name in _END:
            words.add("end of file")
        elif name in _WORDS:
            words.add(_WORDS[name])
        elif name in terminals:
            words.add(terminals[name])
    # quoted symbols first, then "a name", "a number", "end of file"
    return sorted(words, key=lambda w: (not w.startswith("'"), w))


def _or_list(words: list[str]) -> str:
    if len(words) > _MAX_EXPECTED:
        return "one of " + ", ".join(words[:_MAX_EXPECTED]) + ", ..."
    if len(words) == 1:
        return words[0]
    return ", ".join(words[:-1]) + " or " + words[-1]


def _found_text(exc: Any, text: str) -> str:
    token = getattr(exc, "token", None)
    if token is not None and str(token):
        return str(token)
    pos = getattr(exc, "pos_in_stream", None)
    if isinstance(pos, int) and 0 <= pos < len(text):
        return text[pos]
    return "input"


def parse_domain_text(text: str, file: str) -> Any:
    return _parse(_parser(_domain_parser()), text, file)


_DOMAIN_PARSER: list[type] = []


def _domain_parser() -> type:
    """`pddl` 0.5's domain parser, reading an action without :precondition (or :effect): its
    transformer indexes the missing optional part (None) and fails with "'NoneType' object is
    not subscriptable". IPC domains have such actions; PDDL allows them."""
    if not _DOMAIN_PARSER:
        from pddl.action import Action
        from pddl.logic.base import And
        from pddl.parser.domain import DomainParser, DomainTransformer

        class _Transformer(DomainTransformer):  # type: ignore[misc]
            def action_def(self, args: Any) -> Any:
                children = [c for c in args[5].children if c is not None]
                body = {children[i][1:]: children[i + 1] for i in range(0, len(children), 2)}
                body.setdefault("precondition", And())
                body.setdefault("effect", And())
                return Action(args[2], args[4], **body)

        class _Parser(DomainParser):  # type: ignore[misc]
            transformer_cls = _Transformer

        _DOMAIN_PARSER.append(_Parser)
    return _DOMAIN_PARSER[0]


def parse_problem_text(text: str, file: str) -> Any:
    return _parse(_parser(_adl_problem_parser()), text, file)


_ADL_PROBLEM_PARSER: list[type] = []


def _adl_problem_parser() -> type:
    """`pddl` 0.5's problem parser with what ADL goals need.

    Its transformer lacks the ``typed_list_variable`` and ``type_def`` rules, so a quantified
    goal fails with "'Tree' object is not iterable"; and it judges a goal's formula by the
    requirements of an inner domain transformer that never saw the domain. Lark binds rule
    callbacks when the parser is built, hence a subclass rather than a patch of an instance.
    """
    if not _ADL_PROBLEM_PARSER:
        from pddl.parser.problem import ProblemParser, ProblemTransformer
        from pddl.requirements import Requirements

        from helm_cli.loading.normalise import PARSER_REQUIREMENTS

        class _Transformer(ProblemTransformer):  # type: ignore[misc]
            def __init__(self) -> None:
                super().__init__()
                self._domain_transformer._extended_requirements = {
                    Requirements(r[1:]) for r in PARSER_REQUIREMENTS
                }

            def typed_list_variable(self, args: Any) -> Any:
                return self._domain_transformer.typed_list_variable(args)

            def type_def(self, args: Any) -> Any:
                return self._domain_transformer.type_def(args)

        class _Parser(ProblemParser):  # type: ignore[misc]
            transformer_cls = _Transformer

        _ADL_PROBLEM_PARSER.append(_Parser)
    return _ADL_PROBLEM_PARSER[0]


_PARSERS: dict[str, Any] = {}  # start symbol -> lark parser with the `pddl` transformer


def _parser(kind: Any) -> Any:
    """The lark parser a `pddl` parser class would build, with its transformer, once per process
    and from the grammar cache (``grammar_cache.py``) when it can be."""
    if kind.start_symbol not in _PARSERS:
        _PARSERS[kind.start_symbol] = build_lark(kind.start_symbol, kind.transformer_cls())
    return _PARSERS[kind.start_symbol]
