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


# every requirement of what helm-cli reads: our own checks (structure.py, build.py) decide what
# is used and refuse what is not supported, and quirks.py warns about requirements used but not
# declared, so the parser only needs to be told that these are allowed
PARSER_REQUIREMENTS = (
    ":strips",
    ":typing",
    ":negative-preconditions",
    ":disjunctive-preconditions",
    ":equality",
    ":existential-preconditions",
    ":universal-preconditions",
    ":conditional-effects",
)
# the name `object` gets where it is used as a type outside (:types ...): `pddl` only knows the
# types that (:types ...) names, and it cannot name `object`; build.py maps it back
OBJECT_ALIAS = "object_"


def declare_requirements_for_parser(text: str) -> str:
    """Declare to `pddl` the requirements of every feature helm-cli reads (see above).

    IPC files often use ``:typing``, ``:equality`` or quantifiers without declaring them; Fast
    Downward and VAL read them, so must we (with a warning from quirks.py). The inserted text
    goes at the end of the (:requirements ...) list, or after the header, keeping the positions
    of every token on earlier lines.
    """
    roots = sexpr.read(text)
    define = roots[0] if roots else None
    if define is None or define.head != "define":
        return text
    reqs = define.section(":requirements")
    costs = any(t.text == "total-cost" for t in define.tokens())
    if reqs is not None and reqs.end_offset >= 0:
        names = {t.text for t in reqs.items if isinstance(t, sexpr.Token)}
        wanted = [r for r in PARSER_REQUIREMENTS if r not in names]
        if costs and ":action-costs" not in names:
            wanted.append(":action-costs")
        if not wanted:
            return text
        return text[: reqs.end_offset] + " " + " ".join(wanted) + text[reqs.end_offset :]
    anchor = _requirements_anchor(define)
    if anchor is None:
        return text
    wanted = list(PARSER_REQUIREMENTS) + ([":action-costs"] if costs else [])
    insert = " (:requirements " + " ".join(wanted) + ")"
    return text[: anchor.end_offset + 1] + insert + text[anchor.end_offset + 1 :]


def _requirements_anchor(define: sexpr.SList) -> sexpr.SList | None:
    """The list that (:requirements ...) follows: (domain NAME), or a problem's (:domain NAME)."""
    lists = list(define.lists())
    if not lists or lists[0].end_offset < 0:
        return None
    if lists[0].head == "problem":
        domain = next((node for node in lists[1:2] if node.head == ":domain"), None)
        return domain if domain is not None and domain.end_offset >= 0 else None
    return lists[0]


def alias_object_type(text: str) -> str:
    """``?x - object`` outside (:types ...): `pddl` rejects ``object`` as an unknown type there
    (assembly does this). Rename it to :data:`OBJECT_ALIAS`, declared in (:types ...)."""
    roots = sexpr.read(text)
    define = roots[0] if roots else None
    if define is None:
        return text
    types = define.section(":types")
    uses: list[sexpr.Token] = []
    for node in define.walk():
        if node is types:
            continue
        previous = ""
        for item in node.items:
            if isinstance(item, sexpr.Token):
                if item.text == "object" and previous == "-":
                    uses.append(item)
                previous = item.text
            else:
                previous = ""
    if not uses:
        return text
    out = text
    for token in sorted(uses, key=lambda t: -t.offset):
        out = out[: token.offset] + OBJECT_ALIAS + out[token.offset + len(token.text) :]
    header = define.items[1] if len(define.items) > 1 else None
    is_problem = isinstance(header, sexpr.SList) and header.head == "problem"
    if is_problem or types is None or types.end_offset < 0:
        return out
    shift = sum(len(OBJECT_ALIAS) - len(t.text) for t in uses if t.offset < types.end_offset)
    end = types.end_offset + shift
    return out[:end] + " " + OBJECT_ALIAS + out[end:]


def keep_first_parent_of_type(text: str) -> str:
    """``(:types t - a ... t - b)``: `pddl` rejects a type listed twice; Fast Downward reads it.
    Keep the first parent (quirks.py warns); blank the later listing of the name."""
    roots = sexpr.read(text)
    define = roots[0] if roots else None
    types = define.section(":types") if define else None
    if types is None:
        return text
    from helm_cli.loading.quirks import types_with_two_parents

    out = text
    for token, group_size in types_with_two_parents(types):
        start, end = token.offset, token.offset + len(token.text)
        if group_size == 1:  # blank "t - b" (up to the end of the parent's name)
            rest = out[end:]
            stripped = rest.lstrip()
            if stripped.startswith("-"):
                after_dash = stripped[1:].lstrip()
                name_len = len(after_dash) - len(
                    after_dash.lstrip("abcdefghijklmnopqrstuvwxyz0123456789_-")
                )
                end += len(rest) - len(after_dash) + name_len
        out = out[:start] + "".join(c if c == "\n" else " " for c in out[start:end]) + out[end:]
    return out


DOMAIN_PASSES: tuple[TextPass, ...] = (
    lowercase,
    drop_object_type_declaration,
    keep_first_parent_of_type,
    alias_object_type,
    declare_requirements_for_parser,
    declare_numeric_fluents_for_action_costs,
)
PROBLEM_PASSES: tuple[TextPass, ...] = (
    lowercase,
    alias_object_type,
    declare_requirements_for_parser,
)


def run(text: str, passes: tuple[TextPass, ...]) -> str:
    for text_pass in passes:
        text = text_pass(text)
    return text
