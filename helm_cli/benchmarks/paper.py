"""The HELM paper's Figure 3 figures, to print beside ours.

Source: ../shared/docs/000_73adbc2110244fcb.txt, lines 323-402 (``\\begin{tabular}`` to
``\\label{tab1}``), the rows that are not commented out. The paper's header labels its second
column ``|ℙ|`` and its third ``C_ℙ``, but the values are the other way round: the column headed
``|ℙ|`` holds 84.07 … 220.69 (far more than any domain's number of predicates) and the one
headed ``C_ℙ`` holds 7, 12, 4, 7, 3 (half of each domain's predicates; the rovers figure caption
says "up to 12 predicates"). Below they are stored the right way round: ``predicates`` is |ℙ|,
``predicates_cost`` is C_ℙ.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass


@dataclass(frozen=True)
class MethodFigures:
    cost: float
    size: float
    seconds: float


@dataclass(frozen=True)
class PaperRow:
    predicates: int  # |ℙ| (printed under the paper's "C_ℙ" header)
    predicates_cost: float  # C_ℙ (printed under the paper's "|ℙ|" header)
    blind: MethodFigures
    heuristic: MethodFigures
    greedy: MethodFigures


def _row(p: int, c: float, *figures: float) -> PaperRow:
    b, h, g = (MethodFigures(*figures[i : i + 3]) for i in (0, 3, 6))
    return PaperRow(p, c, b, h, g)


# (domain, |F|) → the paper's averages over its 30 problems; paper column order per method:
# cost, size, time (s), on a 12-core Xeon with 64 GB RAM
PAPER: Mapping[tuple[str, int], PaperRow] = {
    ("barman", 1): _row(7, 84.07, 6.87, 1, 2.43, 6.87, 1, 2.08, 6.87, 1, 3.61),
    ("barman", 2): _row(7, 84, 8.94, 1.22, 6.35, 8.94, 1.22, 5.71, 9.90, 1.39, 6.05),
    ("barman", 4): _row(7, 90.7, 17.19, 1.77, 24.99, 17.19, 1.77, 23.7, 18.45, 1.97, 10.34),
    ("rovers", 1): _row(12, 168.66, 3.58, 1, 7.86, 3.58, 1, 5.22, 3.58, 1, 19.18),
    ("rovers", 2): _row(12, 188.83, 6.13, 1.48, 51.36, 6.12, 1.48, 34.04, 6.26, 1.52, 30.5),
    ("rovers", 4): _row(12, 192.83, 10.87, 2, 203.83, 10.87, 2, 181.87, 11.42, 2.19, 49.32),
    ("satellite", 1): _row(4, 53.01, 18.73, 1, 2.23, 18.73, 1, 1.92, 18.73, 1, 1.49),
    ("satellite", 2): _row(4, 60.77, 32, 1.61, 7.21, 32, 1.6, 5.86, 32.53, 1.7, 3.04),
    ("satellite", 4): _row(4, 62.73, 43.27, 2.29, 18.67, 43.27, 2.29, 16.42, 43.88, 2.39, 5.85),
    ("woodworking", 1): _row(7, 156.71, 14.45, 1, 2.84, 14.45, 1, 2.23, 14.45, 1, 3.35),
    ("woodworking", 2): _row(7, 146.33, 20.62, 1.21, 6.88, 20.62, 1.21, 4.93, 21.38, 1.38, 6.25),
    ("woodworking", 4): _row(7, 154, 28.62, 1.69, 24.70, 28.62, 1.69, 19.49, 30.41, 2, 12.13),
    ("sokoban", 1): _row(3, 220.6, 51.21, 1, 1.51, 51.21, 1, 1.35, 51.21, 1, 1.28),
    ("sokoban", 2): _row(3, 151.72, 94.52, 1.55, 3.93, 94.52, 1.55, 3.35, 98.31, 1.73, 2.59),
    ("sokoban", 4): _row(3, 220.69, 136.41, 2.22, 8.75, 136.41, 2.22, 8.3, 141.93, 2.37, 5.23),
}

PAPER_DOMAIN_NAMES: Mapping[str, str] = {
    "barman": "Barman",
    "rovers": "Rover",
    "satellite": "Satellite",
    "woodworking": "Woodworking",
    "sokoban": "Sokoban",
}
