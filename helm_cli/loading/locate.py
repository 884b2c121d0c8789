"""Source positions for names that the `pddl` AST no longer positions."""

from __future__ import annotations

from dataclasses import dataclass

from helm_cli.errors import SourceLocation
from helm_cli.loading.sexpr import SList, Token, find_token
from helm_cli.loading.structure import typed_items


@dataclass(frozen=True)
class Locator:
    """Finds source positions for names that the `pddl` AST no longer positions."""

    file: str
    define: SList

    def section(self, keyword: str, name: str | None = None) -> SList | None:
        for child in self.define.lists():
            if child.head == keyword:
                second = child.items[1] if len(child.items) > 1 else None
                if name is None or (isinstance(second, Token) and second.text == name):
                    return child
        return None

    def position(self, keyword: str, name: str) -> tuple[int, str]:
        """Where ``name`` is declared in a typed-list section: a deterministic order for names
        the `pddl` AST keeps in sets."""
        section = self.section(keyword)
        token = find_token(section, name) if section else None
        return (token.offset if token else 0, name)

    def token(self, scope: SList | None, text: str) -> SourceLocation:
        token = find_token(scope, text) or find_token(self.define, text)
        if token is None:
            return (
                SourceLocation(self.file, scope.line, scope.column)
                if scope
                else SourceLocation(self.file)
            )
        return SourceLocation(self.file, token.line, token.column)

    def unbound(self, scope: SList | None, variable: str) -> SourceLocation:
        """Where ``variable`` is used outside every quantifier that declares it (the use that an
        "undeclared variable" error is about), else its first occurrence."""

        def walk(node: SList, bound: frozenset[str]) -> Token | None:
            items = node.items
            if node.head in {"forall", "exists"} and len(items) > 1 and isinstance(items[1], SList):
                declared = {t.text for t in items[1].items if isinstance(t, Token)}
                bound, items = bound | declared, items[2:]
            elif node.head == ":action":
                items = [i for i in items if not (isinstance(i, SList) and i is _params(node))]
            for item in items:
                if isinstance(item, Token):
                    if item.text == variable and variable not in bound:
                        return item
                else:
                    found = walk(item, bound)
                    if found is not None:
                        return found
            return None

        token = walk(scope, frozenset()) if scope is not None else None
        if token is None:
            return self.token(scope, variable)
        return SourceLocation(self.file, token.line, token.column)

    def atom_node(self, scope: SList | None, predicate: str, args: tuple[str, ...]) -> SList | None:
        """The first list in ``scope`` that reads ``(predicate args...)``, else one headed by it."""
        candidates = [
            node for node in (scope.walk() if scope else iter(())) if node.head == predicate
        ]
        for node in candidates:
            if tuple(t.text for t in node.items[1:] if isinstance(t, Token)) == args:
                return node
        return candidates[0] if candidates else None

    def atom(self, scope: SList | None, predicate: str, args: tuple[str, ...]) -> SourceLocation:
        node = self.atom_node(scope, predicate, args)
        if node is None:
            return self.token(scope, predicate)
        return SourceLocation(self.file, node.line, node.column)

    def argument(
        self, scope: SList | None, predicate: str, args: tuple[str, ...], index: int
    ) -> SourceLocation:
        """The ``index``-th (0-based) argument token of the atom, else the atom's ``(``."""
        node = self.atom_node(scope, predicate, args)
        item = node.items[index + 1] if node is not None and index + 1 < len(node.items) else None
        if isinstance(item, Token):
            return SourceLocation(self.file, item.line, item.column)
        return self.atom(scope, predicate, args)

    def type_token(self, scope: SList | None, type_name: str) -> SourceLocation:
        """Where ``type_name`` is used as a type (after ``-``) in the typed list ``scope``."""
        for token, is_type in typed_items(scope.items[1:] if scope else []):
            if is_type and token.text == type_name:
                return SourceLocation(self.file, token.line, token.column)
        return self.token(scope, type_name)


def _params(action: SList) -> SList | None:
    items = action.items
    for i, item in enumerate(items[:-1]):
        if isinstance(item, Token) and item.text == ":parameters":
            following = items[i + 1]
            return following if isinstance(following, SList) else None
    return None
