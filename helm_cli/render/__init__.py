"""Rendering: pure functions from result objects to rich text, JSON-ready dicts and Markdown.

Node names are the same everywhere (text, Markdown, DOT): the complete lattice's top is
"top (knows none of ℙ)", the empty model is "the robot's model (knows everything)", a level
is its name with what it does not know. Long lists are cut to ``LIMIT`` items with a count,
unless ``verbose``.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from rich.text import Text

LIMIT = 8  # items of a list shown before "and N more" (--verbose shows all)
TOP = "top"
ROBOT = "robot"

Segments = list[tuple[str, str]]  # (text, rich style; "" for none)

# the characters rich's Text drops (rich.control.strip_control_codes): BEL, BS, VT, FF, CR
_RICH_STRIPPED = {7: None, 8: None, 11: None, 12: None, 13: None}


def number(value: float) -> int | float:
    """Costs print as integers when they are integers: ``10``, not ``10.0``."""
    return int(value) if float(value).is_integer() else value


def listing(items: Sequence[str], verbose: bool = False, what: str = "", limit: int = LIMIT) -> str:
    """``a, b, c and 17 more (20 predicates; --verbose lists them)``."""
    if verbose or len(items) <= limit:
        return ", ".join(items)
    rest = len(items) - limit
    noun = f"{len(items)} {what}; " if what else ""
    return f"{', '.join(items[:limit])} and {rest} more ({noun}--verbose lists them)"


def short_name(name: str) -> str:
    """A node's name in tables and per-foil lines."""
    if name == TOP:
        return "top (knows none of ℙ)"
    if name == ROBOT:
        return "the robot's model (knows everything)"
    return name


def node_label(
    name: str,
    unknown: Sequence[str],
    known: Sequence[str] = (),
    verbose: bool = False,
) -> str:
    """A node with what it means: a level's name with what it does not know.

    ``known`` (the rest of ℙ) lets a node of the complete lattice near its top read as
    "knows only x of ℙ", which is shorter and clearer than listing what it does not know.
    """
    if name == TOP and unknown:
        return f"top (knows none of ℙ: {listing(unknown, verbose, 'predicates')})"
    if name in (TOP, ROBOT):
        return short_name(name)
    if not unknown:
        return f"{name} (knows everything: the robot's model)"
    if name.startswith("{"):  # a node of the complete lattice: it has no name of its own
        if known and len(known) < len(unknown):
            return f"knows only {listing(known, verbose, 'predicates')} of ℙ"
        return f"does not know {listing(unknown, verbose, 'predicates')}"
    return f"{name} (does not know {listing(unknown, verbose, 'predicates')})"


def styled(segments: Segments) -> Text:
    from rich.text import Text

    text = Text()
    for piece, style in segments:
        text.append(piece, style=style or None)
    return text


def plain(segments: Segments) -> str:
    """The characters rich writes for ``styled(segments)`` to a pipe (soft wrap, no colour):
    control codes dropped and tabs expanded as rich does."""
    text = "".join(piece for piece, _ in segments).translate(_RICH_STRIPPED)
    if "\t" in text:
        text = "\n".join(line.expandtabs(8) for line in text.split("\n"))
    return text
