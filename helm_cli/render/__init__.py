"""Rendering: pure functions from result objects to rich text, JSON-ready dicts and Markdown."""

from __future__ import annotations


def number(value: float) -> int | float:
    """Costs print as integers when they are integers: ``10``, not ``10.0``."""
    return int(value) if float(value).is_integer() else value
