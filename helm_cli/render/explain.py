"""`helm-cli explain` results as rich text, JSON (schema ``helm-cli/explain/1``) and Markdown."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from helm_cli.abstraction.consistency import FoilStatus
from helm_cli.explain.request import ExplainReport
from helm_cli.render import LIMIT, Segments, listing, node_label, number, plain, short_name
from helm_cli.render.validation import validation_json

if TYPE_CHECKING:
    from rich.console import RenderableType

SCHEMA = "helm-cli/explain/1"


def explain_json(report: ExplainReport) -> dict[str, Any]:
    search = report.search
    return {
        "schema": SCHEMA,
        "domain": report.request.domain,
        "problem": report.request.problem,
        "semantics": report.request.semantics,
        "abstractable_predicates": list(report.predicates),
        "costs": {p: number(c) for p, c in report.costs.items()},
        "robot_plan": validation_json(report.plan) if report.plan else None,
        "explanations": [
            {
                "predicates": list(e.explanation.predicates),
                "cost": number(e.explanation.cost),
                "size": e.explanation.size,
                "updates": [
                    {
                        "name": u.name,
                        "kind": u.kind.value,
                        "action": u.action,
                        "literal": u.literal,
                        "sentence": u.sentence(),
                    }
                    for u in e.updates
                ],
                "foils": [
                    {
                        "foil": f.foil,
                        "model": f.model,
                        "verdict": f.verdict.value,
                        "blocked_steps": list(f.blocked_steps),
                        "unreachable_goals": list(f.unreachable_goals),
                        "reason": f.reason,
                    }
                    for f in e.failures
                ],
            }
            for e in report.explanations
        ],
        "excluded_foils": [
            {"foil": f.foil, "status": f.status.value, "reason": f.reason}
            for f in report.abstraction.foils
            if f.status is not FoilStatus.CONSIDERED
        ],
        "minimal_abstraction_set": [
            {"name": name, "unknown": list(unknown)} for name, unknown in report.models
        ],
        "user": report.request.user,
        "warnings": list(report.abstraction.warnings),
        "method": report.request.method,
        "heuristic": report.request.heuristic or None,
        "optimal": bool(search and search.optimal),
        "status": search.status.value if search else "nothing-to-explain",
        "stopped": report.stopped,
        "message": search.message if search else report.abstraction.note,
        "checks": search.checks if search else 0,
        "seconds": round(report.seconds, 3),
    }


def _models_line(report: ExplainReport, verbose: bool, code: bool = False) -> str:
    known_all = report.predicates
    labels = []
    for name, unknown in report.models:
        shown = [f"`{p}`" for p in unknown] if code else list(unknown)
        known = [p for p in known_all if p not in unknown]
        labels.append(node_label(name, shown, known, verbose))
    if report.user_model is not None:
        name, unknown = report.user_model
        shown = [f"`{p}`" for p in unknown] if code else list(unknown)
        return f"the user's model (--user): {node_label(name, shown, (), verbose)}"
    return f"minimal abstraction set: {listing(labels, verbose, 'models') or 'empty'}"


def _why(steps: tuple[str, ...], verbose: bool) -> tuple[list[str], int]:
    if verbose or len(steps) <= LIMIT:
        return list(steps), 0
    return list(steps[:LIMIT]), len(steps) - LIMIT


def explain_lines(report: ExplainReport, verbose: bool = False) -> Segments:
    """The text report, one (line, rich style) per line: rich renders them on a terminal, the
    plain path joins them (rich prints exactly the characters to a pipe)."""
    parts: Segments = []
    for warning in report.abstraction.warnings:
        parts.append((f"warning: {warning}", "yellow"))
    if report.plan is not None:
        parts.append(
            (
                f"robot plan {report.plan.plan}: valid ({report.plan.length} steps, "
                f"cost {number(report.plan.cost)})",
                "",
            )
        )
    for excluded in report.abstraction.foils:
        if excluded.status is not FoilStatus.CONSIDERED:
            parts.append(
                (
                    f"excluded foil {excluded.foil}: {excluded.status.value}: {excluded.reason}",
                    "yellow",
                )
            )
    if not report.explanations:
        parts.append(
            (
                report.search.message
                if report.search
                else f"nothing to explain: {report.abstraction.note}",
                "bold",
            )
        )
    for rank, e in enumerate(report.explanations, start=1):
        ex = e.explanation
        parts.append(
            (
                f"\nexplanation {rank}: reveal {', '.join(ex.predicates)} "
                f"(cost {number(ex.cost)}, size {ex.size})",
                "bold",
            )
        )
        for u in e.updates:
            parts.append((f"  {u.name}: {u.sentence()}", ""))
        for f in e.failures:
            parts.append(
                (
                    f"  {f.foil} now fails for {short_name(f.model)}:",
                    "green" if f.verdict.value == "invalid" else "red",
                )
            )
            shown, more = _why(f.blocked_steps, verbose)
            for step in shown:
                parts.append((f"    {step}", ""))
            if more:
                parts.append((f"    ... and {more} more blocked steps (--verbose lists them)", ""))
            for goal in f.unreachable_goals:
                parts.append((f"    goal {goal} cannot be reached", ""))
            if not f.blocked_steps and not f.unreachable_goals:
                parts.append((f"    {f.reason}", ""))
    parts.append((f"\n{_models_line(report, verbose)}", ""))
    if report.search is not None:
        s = report.search
        proof = "optimal (proven)" if s.optimal else "not proven optimal"
        parts.append(
            (f"method {s.method}: {proof}; {s.checks} foil checks; {report.seconds:.2f} s", "")
        )
        if s.message:
            parts.append((f"  {s.message}", ""))
    return parts


def explain_text(report: ExplainReport, verbose: bool = False) -> RenderableType:
    from rich.console import Group
    from rich.text import Text

    return Group(*(Text(line, style=style) for line, style in explain_lines(report, verbose)))


def explain_plain(report: ExplainReport, verbose: bool = False) -> str:
    """What ``console.print(explain_text(report, verbose))`` writes to a pipe."""
    return "".join(plain([(line, "")]) + "\n" for line, _ in explain_lines(report, verbose))


def explain_markdown(report: ExplainReport, verbose: bool = False) -> str:
    lines = [f"# Explanations for `{report.request.problem}`", ""]
    lines += [f"> warning: {w}" for w in report.abstraction.warnings]
    if report.abstraction.warnings:
        lines.append("")
    for rank, e in enumerate(report.explanations, start=1):
        ex = e.explanation
        lines += [
            f"## {rank}. Reveal {', '.join(f'`{p}`' for p in ex.predicates)} "
            f"(cost {number(ex.cost)})",
            "",
        ]
        lines += [f"- `{u.name}`: {u.sentence()}" for u in e.updates]
        lines.append("")
        for f in e.failures:
            shown, more = _why(f.blocked_steps, verbose)
            if more:
                shown.append(f"and {more} more blocked steps (--verbose lists them)")
            why = (
                "; ".join([*shown, *(f"goal {g} cannot be reached" for g in f.unreachable_goals)])
                or f.reason
            )
            lines.append(f"- **{f.foil}** now fails for {short_name(f.model)}: {why}")
        lines.append("")
    excluded_foils = [f for f in report.abstraction.foils if f.status is not FoilStatus.CONSIDERED]
    if excluded_foils:
        lines += (
            ["## Excluded foils", ""]
            + [f"- `{f.foil}`: {f.status.value}: {f.reason}" for f in excluded_foils]
            + [""]
        )
    line = _models_line(report, verbose, code=True)
    lines += [line[:1].upper() + line[1:] + ".", ""]
    if report.search:
        lines.append(
            f"Method `{report.search.method}`, "
            f"{'optimal' if report.search.optimal else 'not proven optimal'}, "
            f"{report.search.checks} foil checks, {report.seconds:.2f} s."
            + (f" {report.search.message.capitalize()}." if report.search.message else "")
        )
    elif report.abstraction.note:
        lines.append(f"Nothing to explain: {report.abstraction.note}.")
    return "\n".join(lines) + "\n"
