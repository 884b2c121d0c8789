"""Rendering: pure functions from result objects to rich text, JSON-ready dicts and Markdown."""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from rich.text import Text

Segments = list[tuple[str, str]]  # (text, rich style; "" for none)

# the characters rich's Text drops (rich.control.strip_control_codes): BEL, BS, VT, FF, CR
_RICH_STRIPPED = {7: None, 8: None, 11: None, 12: None, 13: None}


def number(value: float) -> int | float:
    """Costs print as integers when they are integers: ``10``, not ``10.0``."""
    return int(value) if float(value).is_integer() else value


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
