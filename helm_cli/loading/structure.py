"""Checks on the positioned S-expression tree, run before `pddl` sees the text.

Two kinds: features helm-cli does not support (found by use, not by declaration, because real
domains often declare ``:adl`` and use only STRIPS), and duplicate definitions, which `pddl`
either accepts silently or rejects without a position.
"""

from __future__ import annotations

from helm_cli.errors import PDDLSemanticError, PDDLSyntaxError, SourceLocation, UnsupportedError
from helm_cli.loading.sexpr import SList, Token

# head of a list → the PDDL requirement that introduces it
_UNSUPPORTED_HEADS: dict[str, str] = {
    "forall": ":universal-preconditions",
    "exists": ":existential-preconditions",
    "or": ":disjunctive-preconditions",
    "imply": ":disjunctive-preconditions",
    "when": ":conditional-effects",
    "oneof": ":non-deterministic",
    "<": ":numeric-fluents",
    ">": ":numeric-fluents",
    "<=": ":numeric-fluents",
    ">=": ":numeric-fluents",
    "assign": ":numeric-fluents",
    "decrease": ":numeric-fluents",
    "scale-up": ":numeric-fluents",
    "scale-down": ":numeric-fluents",
    "at": ":timed-initial-literals",
    "preference": ":preferences",
}
_UNSUPPORTED_SECTIONS: dict[str, str] = {
    ":derived": ":derived-predicates",
    ":durative-action": ":durative-actions",
    ":constraints": ":constraints",
}
_ARITHMETIC = {"+", "-", "*", "/"}
_SUPPORTED_HINT = (
    "helm-cli supports STRIPS with typing, constants, negative preconditions, equality and "
    "action costs; compile the feature away first (e.g. with the Fast Downward translator)"
)


def _at(file: str, node: SList | Token) -> SourceLocation:
    return SourceLocation(file, node.line, node.column)


def _unsupported(file: str, node: SList | Token, requirement: str, what: str) -> UnsupportedError:
    return UnsupportedError(
        f"unsupported: {requirement} ({what}) at {file}:{node.line}",
        _at(file, node),
        _SUPPORTED_HINT,
    )


def define_block(roots: list[SList], file: str, kind: str) -> SList:
    """The ``(define ...)`` list; anything else at top level is an error with a position."""
    if not roots or roots[0].head != "define":
        where = roots[0] if roots else None
        location = _at(file, where) if where else SourceLocation(file, 1, 1)
        raise PDDLSyntaxError(
            f"expected '(define ({kind} NAME) ...)'",
            location,
            f"is this a PDDL {kind} file?",
        )
    return roots[0]


def check_formula(file: str, node: SList, in_init: bool = False) -> None:
    """Reject quantifiers, disjunction, conditional effects and numeric conditions anywhere below."""
    for sub in node.walk():
        head = sub.head
        if head is None:
            continue
        if head == "at" and not in_init:
            continue  # ``at`` is an ordinary predicate name outside :init (rovers uses it)
        if head == "at" and in_init:
            second = sub.items[1] if len(sub.items) > 1 else None
            if not (isinstance(second, Token) and _is_number(second.text)):
                continue
        if head in _UNSUPPORTED_HEADS:
            raise _unsupported(file, sub, _UNSUPPORTED_HEADS[head], f"'{head}'")
        if head == "not" and len(sub.items) == 2 and isinstance(sub.items[1], SList):
            inner = sub.items[1].head
            if inner in {"and", "not"}:
                raise _unsupported(
                    file, sub, ":disjunctive-preconditions", "negation of a compound formula"
                )
        if head == "increase":
            _check_increase(file, sub)
        if head == "=" and any(isinstance(item, SList) for item in sub.items[1:]) and not in_init:
            raise _unsupported(file, sub, ":numeric-fluents", "numeric comparison")


def _check_increase(file: str, node: SList) -> None:
    target = node.items[1] if len(node.items) > 1 else None
    if not (isinstance(target, SList) and target.head == "total-cost" and len(target.items) == 1):
        raise _unsupported(file, node, ":numeric-fluents", "'increase' of a fluent other than total-cost")
    amount = node.items[2] if len(node.items) > 2 else None
    if isinstance(amount, SList) and amount.head in _ARITHMETIC:
        raise _unsupported(file, amount, ":numeric-fluents", "arithmetic in an action cost")
    if isinstance(amount, Token) and not _is_number(amount.text):
        raise _unsupported(file, amount, ":numeric-fluents", f"cost '{amount.text}'")


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def check_domain_structure(file: str, define: SList) -> None:
    for section in define.lists():
        head = section.head or ""
        if head in _UNSUPPORTED_SECTIONS:
            raise _unsupported(file, section, _UNSUPPORTED_SECTIONS[head], f"'{head}'")
        if head == ":action":
            check_formula(file, section)
            _check_duplicate_params(file, section)
    _check_duplicates(file, define, ":predicates", _list_heads)
    _check_duplicates(file, define, ":types", _typed_names)
    _check_duplicates(file, define, ":constants", _typed_names)
    _check_duplicate_actions(file, define)


def check_problem_structure(file: str, define: SList) -> None:
    for section in define.lists():
        head = section.head or ""
        if head == ":constraints":
            raise _unsupported(file, section, ":constraints", "':constraints'")
        if head == ":init":
            check_formula(file, section, in_init=True)
        if head == ":goal":
            check_formula(file, section)
    _check_duplicates(file, define, ":objects", _typed_names)


def _list_heads(section: SList) -> list[Token]:
    return [item.items[0] for item in section.lists() if item.items and isinstance(item.items[0], Token)]


def _typed_names(section: SList) -> list[Token]:
    """Names declared in a typed list, skipping the types after ``-`` (and ``(either ...)``)."""
    names: list[Token] = []
    after_dash = False
    for item in section.items[1:]:
        if isinstance(item, Token):
            if item.text == "-":
                after_dash = True
            elif after_dash:
                after_dash = False
            else:
                names.append(item)
        else:
            after_dash = False
    return names


def _check_duplicates(file: str, define: SList, keyword: str, names_of: object) -> None:
    section = define.section(keyword)
    if section is None:
        return
    seen: dict[str, Token] = {}
    for token in names_of(section):  # type: ignore[operator]
        first = seen.get(token.text)
        if first is not None:
            what = keyword.lstrip(":").rstrip("s")
            raise PDDLSemanticError(
                f"duplicate {what} '{token.text}' (first defined at line {first.line})",
                _at(file, token),
                f"remove or rename one of the two definitions of '{token.text}'",
            )
        seen[token.text] = token


def _check_duplicate_actions(file: str, define: SList) -> None:
    seen: dict[str, Token] = {}
    for section in define.lists():
        if section.head == ":action" and len(section.items) > 1:
            name = section.items[1]
            if isinstance(name, Token):
                if name.text in seen:
                    raise PDDLSemanticError(
                        f"duplicate action '{name.text}' (first defined at line "
                        f"{seen[name.text].line})",
                        _at(file, name),
                        "action names must be unique; rename one of them",
                    )
                seen[name.text] = name


def _check_duplicate_params(file: str, action: SList) -> None:
    items = action.items
    for i, item in enumerate(items):
        if isinstance(item, Token) and item.text == ":parameters" and i + 1 < len(items):
            params = items[i + 1]
            if isinstance(params, SList):
                wrapper = SList(params.line, params.column, params.offset, [Token("", 0, 0, 0), *params.items])
                seen: set[str] = set()
                for token in _typed_names(wrapper):
                    if token.text in seen:
                        raise PDDLSemanticError(
                            f"duplicate parameter '{token.text}' in action '{_name(action)}'",
                            _at(file, token),
                            "each parameter of an action needs its own name",
                        )
                    seen.add(token.text)


def _name(action: SList) -> str:
    second = action.items[1] if len(action.items) > 1 else None
    return second.text if isinstance(second, Token) else "?"
