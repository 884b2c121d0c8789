"""Named text passes that make real IPC files acceptable to `pddl` 0.5 without editing them.

Each pass takes and returns the text, keeping line and column of every untouched token where it
can, so that later error messages still point into the user's file. Like the Fast Downward
translator's normalisation, each pass is small, named and runs in a fixed order.
"""

from __future__ import annotations

from collections.abc import Callable

from helm_cli.loading import sexpr

TextPass = Callable[[str], str]


def lowercase(text: str) -> str:
    """PDDL is case-insensitive; `pddl` is not. Lower-casing ASCII keeps every offset."""
    return text.lower()


def _requirements(text: str) -> sexpr.SList | None:
    roots = sexpr.read(text)
    define = roots[0] if roots else None
    return define.section(":requirements") if define else None


def declare_numeric_fluents_for_action_costs(text: str) -> str:
    """`pddl` wants ``:numeric-fluents`` for ``(increase (total-cost) (f ?x))``.

    IPC domains declare only ``:action-costs`` for that (woodworking does); it is legal PDDL 3.1.
    Our own check in :mod:`.structure` still rejects numeric fluents beyond total-cost, so adding
    the requirement here only lets the parser through.
    """
    reqs = _requirements(text)
    if reqs is None or reqs.end_offset < 0:
        return text
    names = {t.text for t in reqs.items if isinstance(t, sexpr.Token)}
    if ":action-costs" not in names or ":numeric-fluents" in names:
        return text
    return text[: reqs.end_offset] + " :numeric-fluents" + text[reqs.end_offset :]


def drop_object_type_declaration(text: str) -> str:
    """``(:types object ...)`` declares the root type again; `pddl` rejects it as a keyword."""
    roots = sexpr.read(text)
    define = roots[0] if roots else None
    types = define.section(":types") if define else None
    if types is None:
        return text
    out = text
    previous = ""
    for item in types.items[1:]:
        if isinstance(item, sexpr.Token) and item.text == "object" and previous != "-":
            out = out[: item.offset] + " " * len(item.text) + out[item.offset + len(item.text) :]
        previous = item.text if isinstance(item, sexpr.Token) else ""
    return out


DOMAIN_PASSES: tuple[TextPass, ...] = (
    lowercase,
    declare_numeric_fluents_for_action_costs,
    drop_object_type_declaration,
)
PROBLEM_PASSES: tuple[TextPass, ...] = (lowercase,)


def run(text: str, passes: tuple[TextPass, ...]) -> str:
    for text_pass in passes:
        text = text_pass(text)
    return text
