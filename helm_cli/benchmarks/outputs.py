"""Write a finished suite's files into DIR: table.md, runs.csv, runs.json and greedy.png."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from helm_cli.benchmarks.plot import PLOT_HINT, plot_available, write_greedy_plot
from helm_cli.benchmarks.records import RunRecord
from helm_cli.benchmarks.render import runs_csv, runs_json, table_markdown
from helm_cli.benchmarks.summary import Row
from helm_cli.errors import OptionError, SourceLocation
from helm_cli.outputs import make_folder, write_output


@dataclass(frozen=True)
class Written:
    files: tuple[Path, ...]
    plot_missing: str  # why greedy.png was not written ("" when it was)


def write_outputs(
    out: Path,
    records: Sequence[RunRecord],
    rows: Sequence[Row],
    methods: Sequence[str],
    config: Mapping[str, Any],
    conditions: str,
) -> Written:
    make_folder(out)
    files = []
    for name, text in (
        ("table.md", table_markdown(rows, methods, conditions)),
        ("runs.csv", runs_csv(records)),
        ("runs.json", runs_json(records, config)),
    ):
        write_output(out / name, text)  # a full disk is an error, not a traceback
        files.append(out / name)
    if not plot_available():
        return Written(tuple(files), f"greedy.png not written: matplotlib is missing; {PLOT_HINT}")
    try:
        write_greedy_plot(rows, out / "greedy.png")
    except OSError as exc:
        raise OptionError(
            f"cannot write: {exc.strerror or exc}",
            SourceLocation(str(out / "greedy.png")),
            "check the disk space and the folder's permissions",
        ) from None
    files.append(out / "greedy.png")
    return Written(tuple(files), "")
