""" "IPC files as they are": what Fast Downward and VAL read although the PDDL texts forbid it.

Each quirk is accepted with a one-line warning pointing at the place (the CLI prints
``warning: FILE:LINE:COL: ...`` on stderr); :mod:`.normalise` makes the text acceptable to
`pddl`. A file that is really broken still gets its located error elsewhere.
"""

from __future__ import annotations

from collections.abc import Iterator

from helm_cli.errors import SourceLocation
from helm_cli.loading.sexpr import SList, Token

Warning_ = tuple[SourceLocation, str]

# what a declared requirement implies (PDDL 1.2 and 3.1; :adl as Fast Downward reads it)
_IMPLIED: dict[str, tuple[str, ...]] = {
    ":adl": (
        ":strips",
        ":typing",
        ":negative-preconditions",
        ":disjunctive-preconditions",
        ":equality",
        ":existential-preconditions",
        ":universal-preconditions",
        ":quantified-preconditions",
        ":conditional-effects",
    ),
    ":quantified-preconditions": (":existential-preconditions", ":universal-preconditions"),
}
_PRECONDITION_KEYS = {":precondition"}
_EFFECT_KEYS = {":effect"}


def declared_requirements(define: SList) -> set[str]:
    section = define.section(":requirements")
    names = {t.text for t in (section.items[1:] if section else []) if isinstance(t, Token)}
    for name in list(names):
        names.update(_IMPLIED.get(name, ()))
    return names


def types_with_two_parents(types: SList) -> Iterator[tuple[Token, int]]:
    """Each later listing of a type already listed under another parent, with the size of its
    group (how many names share that ``- parent``)."""
    parent_of: dict[str, str] = {}
    group: list[Token] = []
    items = types.items[1:]
    i = 0
    while i <= len(items):
        item = items[i] if i < len(items) else None
        if isinstance(item, Token) and item.text == "-" and i + 1 < len(items):
            parent_item = items[i + 1]
            parent = parent_item.text if isinstance(parent_item, Token) else "(either)"
            for token in group:
                first = parent_of.get(token.text)
                if first is None:
                    parent_of[token.text] = parent
                elif first != parent:
                    yield token, len(group)
            group = []
            i += 2
            continue
        if isinstance(item, Token):
            group.append(item)
        elif item is None:
            for token in group:
                parent_of.setdefault(token.text, "object")
        i += 1


def _two_parents(file: str, define: SList) -> list[Warning_]:
    types = define.section(":types")
    if types is None:
        return []
    out = []
    first_parent: dict[str, str] = {}
    previous: list[Token] = []
    items = types.items[1:]
    for index, item in enumerate(items):
        if isinstance(item, Token) and item.text == "-" and index + 1 < len(items):
            parent = items[index + 1]
            name = parent.text if isinstance(parent, Token) else "(either ...)"
            for token in previous:
                first_parent.setdefault(token.text, name)
            previous = []
        elif isinstance(item, Token) and (index == 0 or _text(items[index - 1]) != "-"):
            previous.append(item)
    for token, _ in types_with_two_parents(types):
        kept = first_parent.get(token.text, "object")
        out.append(
            (
                _at(file, token),
                f"type '{token.text}' is listed under a second parent; helm-cli keeps its "
                f"first parent '{kept}' (as one type tree)",
            )
        )
    return out


def _object_redeclared(file: str, define: SList) -> list[Warning_]:
    types = define.section(":types")
    if types is None:
        return []
    items = types.items[1:]
    out = []
    for index, item in enumerate(items):
        follows_dash = index > 0 and _text(items[index - 1]) == "-"
        if isinstance(item, Token) and item.text == "object" and not follows_dash:
            out.append(
                (
                    _at(file, item),
                    "'object' is the root type and is listed again in (:types ...); ignored",
                )
            )
    return out


def _text(item: Token | SList) -> str:
    return item.text if isinstance(item, Token) else ""


def _at(file: str, node: Token | SList) -> SourceLocation:
    return SourceLocation(file, node.line, node.column)


def _uses(define: SList) -> Iterator[tuple[str, Token | SList]]:
    """(requirement, where) for each use of a feature that needs a requirement."""
    types = define.section(":types")
    if types is not None and any(_text(t) == "-" for t in types.items):
        yield ":typing", types
    for section in define.lists():
        if section.head in {":predicates", ":constants", ":objects"}:
            for node in [section, *section.lists()]:
                for token in node.items:
                    if isinstance(token, Token) and token.text == "-":
                        yield ":typing", token
        if section.head == ":action":
            for i, item in enumerate(section.items[:-1]):
                body = section.items[i + 1]
                if not isinstance(item, Token) or not isinstance(body, SList):
                    continue
                if item.text == ":parameters":
                    for token in body.items:
                        if isinstance(token, Token) and token.text == "-":
                            yield ":typing", token
                if item.text in _PRECONDITION_KEYS:
                    yield from _condition_uses(body)
                if item.text in _EFFECT_KEYS:
                    yield from _effect_uses(body)
        if section.head == ":goal":
            for body in section.lists():
                yield from _condition_uses(body)
        if section.head == ":functions" and any(n.head == "total-cost" for n in section.lists()):
            yield ":action-costs", section


def _condition_uses(node: SList) -> Iterator[tuple[str, Token | SList]]:
    head = node.head
    if head == "=":
        yield ":equality", node
    elif head == "not":
        inner = node.items[1] if len(node.items) > 1 else None
        if isinstance(inner, SList) and inner.head not in {"and", "or", "imply", "not"} | {
            "exists",
            "forall",
        }:
            if inner.head != "=":
                yield ":negative-preconditions", node
        elif isinstance(inner, SList):
            yield ":disjunctive-preconditions", node
    elif head in {"or", "imply"}:
        yield ":disjunctive-preconditions", node
    elif head == "exists":
        yield ":existential-preconditions", node
    elif head == "forall":
        yield ":universal-preconditions", node
    children = list(node.lists())
    if head in {"exists", "forall"} and children:
        children = children[1:]
    for child in children:
        yield from _condition_uses(child)


def _effect_uses(node: SList) -> Iterator[tuple[str, Token | SList]]:
    head = node.head
    children = list(node.lists())
    if head == "forall":
        yield ":conditional-effects", node
        children = children[1:]
    if head == "when":
        yield ":conditional-effects", node
        if children:
            yield from _condition_uses(children[0])
            children = children[1:]
    for child in children:
        if head in {"and", "forall", "when"}:
            yield from _effect_uses(child)


def _undeclared(
    file: str, define: SList, declared: set[str], also: set[str] | None = None
) -> list[Warning_]:
    have = declared | (also or set())
    out = []
    reported: set[str] = set()
    for requirement, where in _uses(define):
        if requirement in have or requirement in reported:
            continue
        reported.add(requirement)
        out.append((_at(file, where), f"requirement '{requirement}' is used but not declared"))
    return out


def used_requirements(define: SList) -> set[str]:
    return {requirement for requirement, _ in _uses(define)}


def domain_warnings(file: str, define: SList) -> list[Warning_]:
    declared = declared_requirements(define)
    return [
        *_undeclared(file, define, declared),
        *_two_parents(file, define),
        *_object_redeclared(file, define),
    ]


def problem_warnings(file: str, define: SList, domain_requirements: set[str]) -> list[Warning_]:
    declared = declared_requirements(define) | domain_requirements
    return _undeclared(file, define, declared)
