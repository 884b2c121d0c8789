"""`helm-cli lattice` results as text, JSON and Graphviz DOT (pure functions)."""

from __future__ import annotations

from typing import Any

from rich.console import Group, RenderableType
from rich.table import Table
from rich.text import Text

from helm_cli.abstraction.consistency import FoilStatus
from helm_cli.abstraction.report import LIST_LIMIT, LatticeReport
from helm_cli.render import listing, node_label, short_name
from helm_cli.semantics.abstract import Verdict

_STYLE = {Verdict.VALID: "green", Verdict.INVALID: "red", Verdict.UNDECIDED: "yellow"}


def lattice_json(report: LatticeReport) -> dict[str, Any]:
    lattice = report.lattice
    doc: dict[str, Any] = {
        "schema": "helm-cli/lattice/1",
        "semantics": report.semantics,
        "predicates": [
            {
                "name": r.name,
                "arity": r.arity,
                "role": "static" if r.static else "fluent",
                "preconditions_of": list(r.preconditions),
                "added_by": list(r.adds),
                "deleted_by": list(r.deletes),
                "in_goal": r.in_goal,
            }
            for r in report.roles
        ],
        "lattice": {
            "kind": "complete" if lattice.complete else "custom",
            "size": lattice.size(),
            "listed": bool(report.nodes),
            "warnings": list(lattice.warnings),
        },
        "nodes": [
            {"name": report.node_name(n), "unknown": report.dropped(n)} for n in report.nodes
        ],
    }
    if report.result is not None:
        doc["foils"] = [
            {"foil": f.foil, "status": f.status.value, "reason": f.reason}
            for f in report.result.foils
        ]
        doc["validity"] = [
            {
                "node": report.node_name(node),
                "unknown": report.dropped(node),
                "foils": {
                    foil: {"verdict": c.verdict.value, "method": c.method, "reason": c.reason}
                    for foil, c in zip(report.foils, row, strict=True)
                },
            }
            for node, row in zip(report.table_nodes, report.table, strict=True)
        ]
        doc["minimal_abstraction_set"] = [
            {"name": report.node_name(n), "unknown": report.dropped(n)}
            for n in report.result.minimal
        ]
        doc["note"] = report.result.note
        doc["warnings"] = list(report.result.warnings)
    return doc


def lattice_text(report: LatticeReport, verbose: bool = False) -> RenderableType:
    parts: list[RenderableType] = []
    roles = Table(title=f"ℙ: {len(report.roles)} abstractable predicates", title_justify="left")
    for column in ("predicate", "role", "precondition of", "added by", "deleted by", "goal"):
        roles.add_column(column)
    for r in report.roles:
        roles.add_row(
            f"{r.name}/{r.arity}",
            "static" if r.static else "fluent",
            ", ".join(r.preconditions) or "-",
            ", ".join(r.adds) or "-",
            ", ".join(r.deletes) or "-",
            "yes" if r.in_goal else "",
        )
    parts.append(roles)
    lattice = report.lattice
    kind = "complete lattice" if lattice.complete else "custom lattice"
    line = Text(f"\n{kind}: {lattice.size()} nodes")
    if not report.nodes and not lattice.complete:
        line.append(
            f" (more than {LIST_LIMIT}: not listed; the table shows the robot's model"
            " and the maximal levels)"
        )
    elif not report.nodes:
        line.append(
            f" (more than {LIST_LIMIT}: not listed; the table shows the robot's model, the top,"
            " and the top minus each predicate)"
        )
    parts.append(line)
    for warning in lattice.warnings:
        parts.append(Text(f"warning: {warning}", style="yellow"))
    for node in report.nodes:
        parts.append(Text(f"  {node_text(report, node, verbose)}"))
    if report.result is not None:
        for warning in report.result.warnings:
            parts.append(Text(f"warning: {warning}", style="yellow"))
        parts.append(Text("\nfoils:"))
        for f in report.result.foils:
            style = "bold" if f.status is FoilStatus.CONSIDERED else "yellow"
            if f.status is FoilStatus.CONSIDERED:
                detail = f" (fails in the robot's model: {f.reason})" if f.reason else ""
            else:
                detail = f" ({f.reason})" if f.reason else ""
            parts.append(Text(f"  {f.foil}: {f.status.value}{detail}", style=style))
        table = Table(title="\nvalidity of each foil in each node", title_justify="left")
        table.add_column("node")
        for foil in report.foils:
            table.add_column(foil)
        for node, row in zip(report.table_nodes, report.table, strict=True):
            table.add_row(
                _node_label(report, node),
                *(Text(c.verdict.value, style=_STYLE[c.verdict]) for c in row),
            )
        parts.append(table)
        minimal = [node_text(report, n, verbose) for n in report.result.minimal]
        names = listing(minimal, verbose, "models") if minimal else "empty"
        parts.append(Text(f"minimal abstraction set 𝕄_min: {names}", style="bold"))
        if report.result.note:
            parts.append(Text(f"  ({report.result.note})"))
    return Group(*parts)


def node_text(report: LatticeReport, node: int, verbose: bool = False) -> str:
    """A node with what it does not know (the listing and 𝕄_min)."""
    known = report.compiled.predicate_names(report.lattice.top & ~node)
    name = report.node_name(node)
    unknown = [] if name == "top" else report.dropped(node)  # ℙ is the table above
    return node_label(name, unknown, known, verbose)


def _node_label(report: LatticeReport, node: int) -> str:
    """A node in the table and the DOT graph: short, and the same name as everywhere else (a
    level's unknown predicates are listed once, above the table)."""
    name = report.node_name(node)
    if report.lattice.complete:
        return node_text(report, node)
    if not node:
        return short_name(name) if name == "robot" else f"{name} (the robot's model)"
    return name


def lattice_dot(report: LatticeReport) -> str:
    """The lattice (or, when large, its top two levels) with 𝕄_min filled."""
    lattice = report.lattice
    minimal = set(report.result.minimal) if report.result else set()
    nodes = list(report.nodes) if report.nodes else [n for n in report.table_nodes if n != 0]
    ids = {n: f"n{i}" for i, n in enumerate(nodes)}
    lines = ["digraph lattice {", "  rankdir=BT;", '  node [shape=box, fontname="Helvetica"];']
    for n in nodes:
        # a custom lattice's nodes keep the names of its file (``robot`` for the bottom it adds)
        name = _node_label(report, n) if lattice.complete else report.node_name(n)
        label = name.replace('"', "'")
        style = ', style=filled, fillcolor="lightblue"' if n in minimal else ""
        lines.append(f'  {ids[n]} [label="{label}"{style}];')
    present = set(nodes)
    if lattice.levels is not None:
        edges = lattice.hasse_edges()
    else:
        edges = [
            (low, low | (1 << i))
            for low in nodes
            for i in range(lattice.top.bit_length())
            if lattice.top >> i & 1 and not low >> i & 1 and (low | (1 << i)) in present
        ]
    for low, high in edges:
        if low in present and high in present:
            gained = ", ".join(report.compiled.predicate_names(high & ~low))
            lines.append(f'  {ids[low]} -> {ids[high]} [label="{gained}", fontsize=9];')
    lines.append("}")
    return "\n".join(lines) + "\n"
