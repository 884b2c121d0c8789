"""A positioned S-expression reader.

The `pddl` library is the parser of record, but its AST keeps no source positions. This reader
gives every token and list its line and column, so that the checks in :mod:`.structure` and
:mod:`.build` can point at the offending symbol, and the text passes in :mod:`.normalise` can
edit tokens in place.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field


@dataclass(frozen=True)
class Token:
    text: str
    line: int
    column: int
    offset: int


@dataclass
class SList:
    """A parenthesised list; ``items`` holds tokens and nested lists in order."""

    line: int
    column: int
    offset: int
    items: list[Token | SList] = field(default_factory=list)
    end_offset: int = -1

    @property
    def head(self) -> str | None:
        first = self.items[0] if self.items else None
        return first.text.lower() if isinstance(first, Token) else None

    def lists(self) -> Iterator[SList]:
        return (item for item in self.items if isinstance(item, SList))

    def walk(self) -> Iterator[SList]:
        """Every list in this subtree, in source order (pre-order)."""
        yield self
        for child in self.lists():
            yield from child.walk()

    def tokens(self) -> Iterator[Token]:
        """Every token in this subtree, in source order."""
        for item in self.items:
            if isinstance(item, Token):
                yield item
            else:
                yield from item.tokens()

    def section(self, keyword: str) -> SList | None:
        """The first direct child list whose head is ``keyword`` (e.g. ``:predicates``)."""
        return next((child for child in self.lists() if child.head == keyword), None)


def tokenize(text: str) -> Iterator[Token]:
    line, column, i, n = 1, 1, 0, len(text)
    while i < n:
        ch = text[i]
        if ch == "\n":
            line, column, i = line + 1, 1, i + 1
        elif ch.isspace():
            column, i = column + 1, i + 1
        elif ch == ";":
            while i < n and text[i] != "\n":
                i += 1
        elif ch in "()":
            yield Token(ch, line, column, i)
            column, i = column + 1, i + 1
        else:
            start = i
            while i < n and not text[i].isspace() and text[i] not in "();":
                i += 1
            yield Token(text[start:i], line, column, start)
            column += i - start


def read(text: str) -> list[SList]:
    """Top-level lists of ``text``; unbalanced parentheses are left to the real parser to report."""
    roots: list[SList] = []
    stack: list[SList] = []
    for token in tokenize(text):
        if token.text == "(":
            node = SList(token.line, token.column, token.offset)
            (stack[-1].items if stack else roots).append(node)
            stack.append(node)
        elif token.text == ")":
            if stack:
                stack.pop().end_offset = token.offset
        elif stack:
            stack[-1].items.append(token)
    return roots


def find_token(root: SList | None, text: str) -> Token | None:
    """The first token equal (case-insensitively) to ``text`` under ``root``."""
    if root is None:
        return None
    wanted = text.lower()
    return next((t for t in root.tokens() if t.text.lower() == wanted), None)


def unclosed(roots: list[SList]) -> SList | None:
    """The innermost list that the text never closes (the missing ``)`` lies inside it)."""
    found: SList | None = None
    for root in roots:
        for node in root.walk():
            if node.end_offset < 0:
                found = node
    return found


def paren_balance(text: str) -> int:
    """How many more ``(`` than ``)`` the text has, outside comments (negative: more ``)``)."""
    balance = 0
    for token in tokenize(text):
        if token.text == "(":
            balance += 1
        elif token.text == ")":
            balance -= 1
    return balance


def token_at(text: str, line: int, column: int) -> Token | None:
    """The token that starts at, or covers, ``line``:``column``."""
    for token in tokenize(text):
        if token.line == line and token.column <= column < token.column + len(token.text):
            return token
        if token.line > line:
            break
    return None
