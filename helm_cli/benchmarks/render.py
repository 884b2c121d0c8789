"""Pure functions from run records and row summaries to table.md, runs.csv and runs.json text."""

from __future__ import annotations

import csv
import io
import json
from collections.abc import Mapping, Sequence
from typing import Any

from helm_cli.benchmarks.paper import PAPER, PAPER_DOMAIN_NAMES, MethodFigures
from helm_cli.benchmarks.records import RunRecord
from helm_cli.benchmarks.summary import MethodSummary, Row

SCHEMA = "helm-cli/bench/1"
CSV_FIELDS = (
    "domain",
    "problem",
    "domain_file",
    "problem_file",
    "plan_file",
    "plan_source",
    "predicate_seed",
    "predicates",
    "predicates_count",
    "predicates_cost",
    "foil_seed",
    "foil_count",
    "foils",
    "method",
    "heuristic",
    "status",
    "cost",
    "size",
    "explanation",
    "checks",
    "seconds_loading",
    "seconds_foils",
    "seconds_mmin",
    "seconds_search",
    "message",
)
# the paper's three methods, by our method names
PAPER_METHODS = (("blind", "blind"), ("astar", "heuristic"), ("greedy", "greedy"))


def runs_json(records: Sequence[RunRecord], config: Mapping[str, Any]) -> str:
    document = {"schema": SCHEMA, "config": dict(config), "runs": [r.as_json() for r in records]}
    return json.dumps(document, indent=1) + "\n"


def runs_csv(records: Sequence[RunRecord]) -> str:
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(CSV_FIELDS)
    for r in records:
        writer.writerow(
            (
                r.domain,
                r.problem,
                r.domain_file,
                r.problem_file,
                r.plan_file,
                r.plan_source,
                r.predicate_seed,
                " ".join(r.predicates),
                len(r.predicates),
                r.predicates_cost,
                r.foil_seed,
                r.foil_count,
                " ".join(r.foils),
                r.method,
                r.heuristic,
                r.status.value,
                "" if r.cost is None else r.cost,
                "" if r.size is None else r.size,
                " ".join(r.explanation),
                r.checks,
                r.seconds.loading,
                r.seconds.foils,
                r.seconds.mmin,
                r.seconds.search,
                r.message,
            )
        )
    return out.getvalue()


def _num(value: float | None, digits: int = 2) -> str:
    return "—" if value is None else f"{value:.{digits}f}"


def _ms(value: float | None) -> str:
    return "—" if value is None else f"{value * 1000:.2f}"


def _domain(name: str) -> str:
    return PAPER_DOMAIN_NAMES.get(name, name)


def _method_cells(m: MethodSummary | None) -> list[str]:
    if m is None:
        return ["—"] * 3
    return [_num(m.cost), _num(m.size), _ms(m.seconds)]


def _table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> list[str]:
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(row) + " |" for row in rows]
    return lines


def _speedup(paper_seconds: float, ours: float | None) -> str:
    if ours is None or ours <= 0:
        return "—"
    return f"{paper_seconds / ours:,.0f}x"


def _gap(gap: float | None) -> str:
    return "—" if gap is None else f"{gap * 100:+.2f}%"


def _paper_gap(blind: MethodFigures, greedy: MethodFigures) -> float:
    return greedy.cost / blind.cost - 1


def table_markdown(rows: Sequence[Row], methods: Sequence[str], conditions: str) -> str:
    lines = [
        "# helm-cli bench --suite paper",
        "",
        conditions,
        "",
        "Times are 𝕄_min plus search (what the paper timed), in **milliseconds**, averaged over",
        "the row's runs; loading (parse, check, compile) is beside them. Costs use the `updates`",
        "cost model. `n` is the number of problems with |F| foils; timed-out runs count at their",
        "incumbent's cost and are listed in the second table, never dropped.",
        "",
        "## Ours",
        "",
    ]
    header = ["Domain", "\\|ℙ\\|", "C_ℙ", "\\|F\\|", "n"]
    for m in methods:
        header += [f"{m} cost", f"{m} size", f"{m} ms"]
    header.append("loading ms")
    body = []
    for row in rows:
        cells = [
            _domain(row.domain),
            _num(row.predicates),
            _num(row.predicates_cost),
            str(row.foil_count),
            str(row.problems),
        ]
        for m in methods:
            cells += _method_cells(row.method(m))
        loading = [s.loading for s in row.methods if s.loading is not None]
        cells.append(_ms(loading[0] if loading else None))
        body.append(cells)
    lines += _table(header, body)
    lines += ["", "## Optimality and timeouts", ""]
    header = ["Domain", "\\|F\\|", "skipped (errors)"]
    for m in methods:
        header += [f"{m} proven optimal", f"{m} timeouts"]
    header.append("greedy vs optimum")
    body = []
    for row in rows:
        cells = [_domain(row.domain), str(row.foil_count), f"{row.skipped} ({row.errors})"]
        for m in methods:
            s = row.method(m)
            cells += ["—", "—"] if s is None else [f"{s.optimal}/{row.problems}", str(s.timeouts)]
        cells.append(_gap(row.greedy_gap))
        body.append(cells)
    lines += _table(header, body)
    lines += _paper_section(rows)
    return "\n".join(lines) + "\n"


def _paper_section(rows: Sequence[Row]) -> list[str]:
    lines = [
        "",
        "## The paper's figures (Figure 3), beside ours",
        "",
        "The paper's table labels its `|ℙ|` and `C_ℙ` columns the wrong way round: the column",
        "headed `|ℙ|` holds 84.07 … 220.69 and the one headed `C_ℙ` holds 7, 12, 4, 7, 3 (half of",
        "each domain's predicates; Rover: 12 predicates, C_ℙ 168.66). They are printed here the",
        "right way round. Paper times are in **seconds** (12-core Xeon, 64 GB); speed-up is the",
        "paper's blind time over our `ihs` time.",
        "",
    ]
    header = [
        "Domain",
        "\\|ℙ\\|",
        "C_ℙ",
        "\\|F\\|",
        "blind cost",
        "blind size",
        "blind s",
        "heuristic cost",
        "heuristic size",
        "heuristic s",
        "greedy cost",
        "greedy size",
        "greedy s",
        "greedy vs blind",
    ]
    body = []
    for row in rows:
        paper = PAPER.get((row.domain, row.foil_count))
        if paper is None:
            continue
        cells = [
            _domain(row.domain),
            str(paper.predicates),
            _num(paper.predicates_cost),
            str(row.foil_count),
        ]
        for figures in (paper.blind, paper.heuristic, paper.greedy):
            cells += [_num(figures.cost), _num(figures.size), _num(figures.seconds)]
        cells.append(_gap(_paper_gap(paper.blind, paper.greedy)))
        body.append(cells)
    lines += _table(header, body)
    lines += ["", "## Speed-up per row", ""]
    header = [
        "Domain",
        "\\|F\\|",
        "paper blind s",
        "our ihs ms",
        "speed-up (paper blind / our ihs)",
        "our blind ms",
        "speed-up (paper blind / our blind)",
        "paper greedy vs blind",
        "our greedy vs optimum",
    ]
    body = []
    for row in rows:
        paper = PAPER.get((row.domain, row.foil_count))
        if paper is None:
            continue
        ihs, blind = row.method("ihs"), row.method("blind")
        body.append(
            [
                _domain(row.domain),
                str(row.foil_count),
                _num(paper.blind.seconds),
                _ms(ihs.seconds if ihs else None),
                _speedup(paper.blind.seconds, ihs.seconds if ihs else None),
                _ms(blind.seconds if blind else None),
                _speedup(paper.blind.seconds, blind.seconds if blind else None),
                _gap(_paper_gap(paper.blind, paper.greedy)),
                _gap(row.greedy_gap),
            ]
        )
    lines += _table(header, body)
    return lines


def rows_json(rows: Sequence[Row]) -> list[dict[str, Any]]:
    out = []
    for row in rows:
        paper = PAPER.get((row.domain, row.foil_count))
        ihs = row.method("ihs")
        out.append(
            {
                "domain": row.domain,
                "foil_count": row.foil_count,
                "problems": row.problems,
                "skipped": row.skipped,
                "errors": row.errors,
                "predicates": row.predicates,
                "predicates_cost": row.predicates_cost,
                "optimum": row.optimum,
                "greedy_gap": row.greedy_gap,
                "methods": {
                    m.method: {
                        "runs": m.runs,
                        "cost": m.cost,
                        "size": m.size,
                        "seconds": m.seconds,
                        "loading": m.loading,
                        "optimal": m.optimal,
                        "timeouts": m.timeouts,
                        "undecided": m.undecided,
                    }
                    for m in row.methods
                },
                "paper_blind_seconds": paper.blind.seconds if paper else None,
                "speedup_ihs_vs_paper_blind": (
                    paper.blind.seconds / ihs.seconds if paper and ihs and ihs.seconds else None
                ),
            }
        )
    return out
