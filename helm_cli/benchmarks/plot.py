"""greedy.png: greedy against the optimum, per domain, like the paper's Figure 3 graph.

matplotlib is an optional extra (``helm-cli[plots]``) and is imported here only, inside
:func:`write_greedy_plot`, so that everything else works without it.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from helm_cli.benchmarks.paper import PAPER_DOMAIN_NAMES
from helm_cli.benchmarks.summary import Row

PLOT_HINT = "install the plots extra: pip install 'helm-cli[plots]' (make install brings it)"


def plot_available() -> bool:
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        return False
    return True


def greedy_points(rows: Sequence[Row]) -> list[tuple[str, int, float, float]]:
    """(domain, |F|, time saved by greedy vs blind in %, greedy's cost increase in %)."""
    points = []
    for row in rows:
        blind, greedy = row.method("blind"), row.method("greedy")
        if blind is None or greedy is None or not blind.seconds or greedy.seconds is None:
            continue
        if row.greedy_gap is None:
            continue
        saved = (blind.seconds - greedy.seconds) / blind.seconds * 100
        points.append((row.domain, row.foil_count, saved, row.greedy_gap * 100))
    return points


def write_greedy_plot(rows: Sequence[Row], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    points = greedy_points(rows)
    domains = list(dict.fromkeys(p[0] for p in points))
    sizes = sorted({p[1] for p in points})
    figure, (left, right) = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    width = 0.8 / max(1, len(sizes))
    for j, size in enumerate(sizes):
        xs, saved, increase = [], [], []
        for i, domain in enumerate(domains):
            match = [p for p in points if p[0] == domain and p[1] == size]
            if match:
                xs.append(i + (j - (len(sizes) - 1) / 2) * width)
                saved.append(match[0][2])
                increase.append(match[0][3])
        left.bar(xs, saved, width, label=f"|F| = {size}")
        right.bar(xs, increase, width, label=f"|F| = {size}")
    labels = [PAPER_DOMAIN_NAMES.get(d, d) for d in domains]
    for axis, title, unit in (
        (left, "time saved by greedy vs blind", "% of blind's time (𝕄_min + search)"),
        (right, "greedy's cost increase over the optimum", "% of the optimal cost"),
    ):
        axis.set_xticks(range(len(domains)), labels)
        axis.set_title(title)
        axis.set_ylabel(unit)
        axis.axhline(0, color="black", linewidth=0.8)
        if points:
            axis.legend()
    figure.suptitle("helm-cli bench --suite paper: greedy set cover against the optimum")
    figure.savefig(path, dpi=120)
    plt.close(figure)
