"""Checks on the positioned S-expression tree, run before `pddl` sees the text.

Three kinds: features helm-cli does not support (found by use, not by declaration, because real
domains often declare ``:adl`` and use only STRIPS); duplicate definitions, which `pddl` either
accepts silently or rejects without a position; and names `pddl` rejects without a position
(unknown types, unknown constants, cyclic type hierarchies). A file whose parentheses do not
balance is left alone: its tree is misleading, and the parser reports the syntax error.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator

from helm_cli.errors import PDDLSemanticError, PDDLSyntaxError, SourceLocation, UnsupportedError
from helm_cli.loading.sexpr import SList, Token
from helm_cli.loading.task import ROOT_TYPE

_NUMERIC_HINT = (
    "only action costs are supported: (increase (total-cost) N) or "
    "(increase (total-cost) (f ?x ...)) with a static function f"
)
_TEMPORAL_HINT = "helm-cli explains classical plans: use instantaneous (:action ...) definitions"

# head of a list → (the PDDL requirement that introduces it, hint)
_UNSUPPORTED_HEADS: dict[str, tuple[str, str]] = {
    "oneof": (
        ":non-deterministic",
        "helm-cli validates deterministic domains only; for an abstract model to validate "
        "against, write it with 'helm-cli abstract ... --semantics strict' (noop writes FOND)",
    ),
    "<": (":numeric-fluents", _NUMERIC_HINT),
    ">": (":numeric-fluents", _NUMERIC_HINT),
    "<=": (":numeric-fluents", _NUMERIC_HINT),
    ">=": (":numeric-fluents", _NUMERIC_HINT),
    "assign": (":numeric-fluents", _NUMERIC_HINT),
    "decrease": (":numeric-fluents", _NUMERIC_HINT),
    "scale-up": (":numeric-fluents", _NUMERIC_HINT),
    "scale-down": (":numeric-fluents", _NUMERIC_HINT),
    "at": (":timed-initial-literals", _TEMPORAL_HINT),
    "preference": (":preferences", "remove the preference; helm-cli handles hard goals only"),
}
_UNSUPPORTED_SECTIONS: dict[str, tuple[str, str]] = {
    ":derived": (
        ":derived-predicates",
        "replace the derived predicate by one that the actions add and delete",
    ),
    ":durative-action": (":durative-actions", _TEMPORAL_HINT),
    ":constraints": (":constraints", "remove the constraints; helm-cli handles hard goals only"),
}
_ARITHMETIC = {"+", "-", "*", "/"}
# lists whose token arguments are not terms (they are left to the parser to judge)
_CONNECTIVES = {"and", "not", "or", "imply", "forall", "exists", "when", "increase", "decrease"}
_QUANTIFIERS = {"forall", "exists"}


def _at(file: str, node: SList | Token) -> SourceLocation:
    return SourceLocation(file, node.line, node.column)


def _unsupported(
    file: str, node: SList | Token, requirement: str, what: str, hint: str
) -> UnsupportedError:
    return UnsupportedError(f"{what} is not supported ({requirement})", _at(file, node), hint)


def define_block(roots: list[SList], file: str, kind: str) -> SList:
    """The ``(define (KIND NAME) ...)`` list; anything else is an error with a position."""
    expected = f"expected '(define ({kind} NAME) ...)'"
    if not roots:
        raise PDDLSyntaxError(
            f"{expected}, found no '('", SourceLocation(file, 1, 1), f"is this a PDDL {kind} file?"
        )
    define = roots[0]
    if define.head != "define":
        raise PDDLSyntaxError(
            f"{expected}, found '{_opening(define)}'",
            _at(file, define),
            f"is this a PDDL {kind} file?",
        )
    header = define.items[1] if len(define.items) > 1 else None
    if isinstance(header, SList) and header.head in {"domain", "problem"} and header.head != kind:
        other = header.head
        raise PDDLSyntaxError(
            f"{expected}, found '(define ({other} ...)': this is a {other} file",
            _at(file, header),
            "pass the domain file first, then the problem file",
        )
    return define


def _opening(node: SList) -> str:
    first = node.items[0] if node.items else None
    return "(" + (first.text if isinstance(first, Token) else "")


def _all_or_nothing(node: SList) -> bool:
    """``(oneof (and EFFECTS) (and))``: the only non-determinism helm-cli reads (its own FOND)."""
    items = node.items
    return (
        len(items) == 3
        and isinstance(items[1], SList)
        and items[1].head == "and"
        and isinstance(items[2], SList)
        and items[2].head == "and"
        and len(items[2].items) == 1
    )


def check_formula(
    file: str, node: SList, in_init: bool = False, allow_nondeterministic: bool = False
) -> None:
    """Reject numeric conditions, timed literals and non-determinism below (ADL is read)."""
    for sub in node.walk():
        head = sub.head
        if head is None:
            continue
        if head == "oneof" and allow_nondeterministic:
            if _all_or_nothing(sub):
                continue
            raise _unsupported(
                file,
                sub,
                ":non-deterministic",
                "'oneof' other than (oneof (and EFFECTS) (and))",
                "helm-cli reads only the all-or-nothing effects it writes itself",
            )
        if head == "at" and not in_init:
            continue  # ``at`` is an ordinary predicate name outside :init (rovers uses it)
        if head == "at" and in_init:
            second = sub.items[1] if len(sub.items) > 1 else None
            if not (isinstance(second, Token) and _is_number(second.text)):
                continue
        if head in _UNSUPPORTED_HEADS:
            requirement, hint = _UNSUPPORTED_HEADS[head]
            raise _unsupported(file, sub, requirement, f"'{head}'", hint)
        if head == "increase":
            _check_increase(file, sub)
        if head == "=" and any(isinstance(item, SList) for item in sub.items[1:]) and not in_init:
            raise _unsupported(
                file, sub, ":numeric-fluents", "numeric comparison '='", _NUMERIC_HINT
            )


def _check_increase(file: str, node: SList) -> None:
    target = node.items[1] if len(node.items) > 1 else None
    if not (isinstance(target, SList) and target.head == "total-cost" and len(target.items) == 1):
        raise _unsupported(
            file,
            node,
            ":numeric-fluents",
            "'increase' of a fluent other than total-cost",
            _NUMERIC_HINT,
        )
    amount = node.items[2] if len(node.items) > 2 else None
    if isinstance(amount, SList) and amount.head in _ARITHMETIC:
        raise _unsupported(
            file, amount, ":numeric-fluents", "arithmetic in an action cost", _NUMERIC_HINT
        )
    if isinstance(amount, Token) and not _is_number(amount.text):
        raise _unsupported(file, amount, ":numeric-fluents", f"cost '{amount.text}'", _NUMERIC_HINT)


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _balanced(define: SList) -> bool:
    return all(node.end_offset >= 0 for node in define.walk())


def check_domain_structure(file: str, define: SList, allow_nondeterministic: bool = False) -> None:
    if not _balanced(define):
        return
    for section in define.lists():
        head = section.head or ""
        if head in _UNSUPPORTED_SECTIONS:
            requirement, hint = _UNSUPPORTED_SECTIONS[head]
            raise _unsupported(file, section, requirement, f"'{head}'", hint)
        if head == ":action":
            check_formula(file, section, allow_nondeterministic=allow_nondeterministic)
            _check_duplicate_params(file, section)
    _check_duplicates(file, define, ":predicates", _list_heads)
    _check_duplicates(file, define, ":types", _declared_type_names)
    _check_duplicates(file, define, ":constants", _typed_names)
    _check_duplicate_actions(file, define)
    _check_type_hierarchy(file, define)
    _check_types_used(file, define)
    _check_constants_used(file, define)


def check_problem_structure(file: str, define: SList) -> None:
    if not _balanced(define):
        return
    for section in define.lists():
        head = section.head or ""
        if head == ":constraints":
            requirement, hint = _UNSUPPORTED_SECTIONS[head]
            raise _unsupported(file, section, requirement, "':constraints'", hint)
        if head == ":init":
            check_formula(file, section, in_init=True)
        if head == ":goal":
            check_formula(file, section)
    _check_duplicates(file, define, ":objects", _typed_names)


def _list_heads(section: SList) -> list[Token]:
    return [
        item.items[0] for item in section.lists() if item.items and isinstance(item.items[0], Token)
    ]


def typed_items(items: list[Token | SList]) -> Iterator[tuple[Token, bool]]:
    """Each token of a typed list with whether it is a type (after ``-`` or in ``(either ...)``)."""
    after_dash = False
    for item in items:
        if isinstance(item, Token):
            if item.text == "-":
                after_dash = True
                continue
            yield item, after_dash
            after_dash = False
        else:
            if after_dash and item.head == "either":
                for token in item.items[1:]:
                    if isinstance(token, Token):
                        yield token, True
            after_dash = False


def _declared_type_names(section: SList) -> list[Token]:
    """Type names of (:types ...) except the quirks that quirks.py warns about instead: the root
    type listed again, and a later listing under a second parent."""
    from helm_cli.loading.quirks import types_with_two_parents

    second = {id(token) for token, _ in types_with_two_parents(section)}
    return [t for t in _typed_names(section) if t.text != ROOT_TYPE and id(t) not in second]


def _typed_names(section: SList) -> list[Token]:
    """Names declared in a typed list, skipping the types after ``-`` (and ``(either ...)``)."""
    return [token for token, is_type in typed_items(section.items[1:]) if not is_type]


def _check_duplicates(
    file: str, define: SList, keyword: str, names_of: Callable[[SList], list[Token]]
) -> None:
    section = define.section(keyword)
    if section is None:
        return
    seen: dict[str, Token] = {}
    for token in names_of(section):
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


def _parameters(action: SList) -> SList | None:
    items = action.items
    for i, item in enumerate(items[:-1]):
        following = items[i + 1]
        if isinstance(item, Token) and item.text == ":parameters" and isinstance(following, SList):
            return following
    return None


def _check_duplicate_params(file: str, action: SList) -> None:
    params = _parameters(action)
    if params is None:
        return
    seen: set[str] = set()
    for token, is_type in typed_items(params.items):
        if is_type:
            continue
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


def _declared_types(define: SList) -> dict[str, Token | None]:
    """Every type of the domain (declared, or used as a supertype in ``:types``) → where."""
    types: dict[str, Token | None] = {ROOT_TYPE: None}
    section = define.section(":types")
    for token, _ in typed_items(section.items[1:] if section else []):
        types.setdefault(token.text, token)
    return types


def _check_type_hierarchy(file: str, define: SList) -> None:
    section = define.section(":types")
    if section is None:
        return
    parent: dict[str, Token] = {}
    pending: list[Token] = []
    for token, is_type in typed_items(section.items[1:]):
        if is_type:
            for name in pending:
                parent.setdefault(name.text, token)
            pending = []
        elif token.text != ROOT_TYPE:
            pending.append(token)
    for start in parent:
        path = [start]
        current = start
        while current in parent:
            current = parent[current].text
            if current == start:
                cycle = " -> ".join([*path, start])
                raise PDDLSemanticError(
                    f"cyclic type hierarchy: {cycle}",
                    _at(file, parent[path[-1]]),
                    "a type cannot be its own supertype; break the cycle in (:types ...)",
                )
            if current in path:
                break
            path.append(current)


def _type_uses(define: SList) -> Iterator[tuple[Token, str]]:
    """Each type token used outside ``:types``, with the definition it appears in."""
    constants = define.section(":constants")
    for token, is_type in typed_items(constants.items[1:] if constants else []):
        if is_type:
            yield token, "(:constants ...)"
    for keyword in (":predicates", ":functions"):
        section = define.section(keyword)
        for skeleton in section.lists() if section else ():
            for token, is_type in typed_items(skeleton.items[1:]):
                if is_type:
                    yield token, f"({keyword} ...)"
    for action in define.lists():
        params = _parameters(action) if action.head == ":action" else None
        for token, is_type in typed_items(params.items if params else []):
            if is_type:
                yield token, f"the parameters of action '{_name(action)}'"


def _check_types_used(file: str, define: SList) -> None:
    declared = _declared_types(define)
    for token, where in _type_uses(define):
        if token.text not in declared:
            names = ", ".join(t for t in declared if t != ROOT_TYPE) or "none"
            raise PDDLSemanticError(
                f"unknown type '{token.text}' in {where}",
                _at(file, token),
                f"declare it in (:types ...); declared: {names}",
            )


def _formula_terms(node: SList) -> Iterator[Token]:
    """Tokens in argument positions of atoms (and ``=``) anywhere below ``node``; the variable
    lists of quantifiers are declarations, not terms."""
    head = node.head
    if head is not None and head not in _CONNECTIVES:
        for item in node.items[1:]:
            if isinstance(item, Token):
                yield item
    children = list(node.lists())
    if head in _QUANTIFIERS and children and node.items[1] is children[0]:
        children = children[1:]
    for child in children:
        yield from _formula_terms(child)


def _check_constants_used(file: str, define: SList) -> None:
    section = define.section(":constants")
    constants = {t.text for t in _typed_names(section)} if section else set()
    for action in define.lists():
        if action.head != ":action":
            continue
        items = action.items
        for i, item in enumerate(items[:-1]):
            body = items[i + 1]
            if not (isinstance(item, Token) and item.text in {":precondition", ":effect"}):
                continue
            if not isinstance(body, SList):
                continue
            for token in _formula_terms(body):
                text = token.text
                if text.startswith("?") or _is_number(text) or text in constants:
                    continue
                raise PDDLSemanticError(
                    f"unknown constant '{text}' in action '{_name(action)}'",
                    _at(file, token),
                    "declare it in (:constants ...), or make it a parameter '?"
                    f"{text}' of the action",
                )
