"""Golden files for `helm-cli explain --json` on IPC problems: the cases, and how to rebuild them.

Each case is one IPC problem, its stored robot plan (``tests/data/plans``), two foils made by
dropping one step of that plan (0-based step indices below), and a choice of ℙ. The JSON output
minus its volatile fields (``seconds``, ``checks``) is stored as ``tests/golden/<case>.json``,
with the benchmark folder written ``$IPC``, the repository ``$REPO`` and the foils' folder
``$FOILS``. ``tests/test_golden.py`` compares the current output with these files exactly.

Run by hand, after checking that a change of output is intended::

    .venv/bin/python tests/golden/regenerate.py            # report which cases differ
    .venv/bin/python tests/golden/regenerate.py --update   # rewrite the golden files
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from click.testing import CliRunner

from helm_cli.cli.main import cli

GOLDEN = Path(__file__).resolve().parent
REPO = GOLDEN.parent.parent
PLANS = REPO / "tests" / "data" / "plans"
VOLATILE = ("seconds", "checks")
RANDOM_HALF = ("--abstract-random", "0.5", "--seed", "1")


@dataclass(frozen=True)
class Case:
    name: str
    domain: str
    problem: str
    dropped: tuple[int, int]  # the foils: the robot plan without step i (0-based)
    options: tuple[str, ...]  # how ℙ is chosen (no option: every predicate)


CASES = (
    Case("rovers-p01-half", "rovers", "p01", (7, 8), RANDOM_HALF),
    Case("rovers-p01-all", "rovers", "p01", (0, 8), ()),
    Case("rovers-p03-half", "rovers", "p03", (8, 9), RANDOM_HALF),
    Case("rovers-p03-all", "rovers", "p03", (6, 10), ()),
    Case("satellite-p01-pfile1-half", "satellite", "p01-pfile1", (0, 4), RANDOM_HALF),
    Case("barman-pfile01-001-half", "barman", "pfile01-001", (0, 1), RANDOM_HALF),
    Case("woodworking-p01-half", "woodworking", "p01", (0, 6), RANDOM_HALF),
    Case("sokoban-p01-half", "sokoban", "p01", (0, 30), RANDOM_HALF),
)


def benchmarks_root() -> Path:
    return Path(os.environ.get("HELM_BENCHMARKS", REPO.parent / "shared" / "benchmarks" / "ipc"))


def plan_steps(path: Path) -> list[str]:
    lines = path.read_text(encoding="utf-8").splitlines()
    return [line.strip() for line in lines if line.strip() and not line.lstrip().startswith(";")]


def write_foils(case: Case, folder: Path) -> list[Path]:
    steps = plan_steps(PLANS / case.domain / f"{case.problem}.plan")
    foils = []
    for dropped in case.dropped:
        assert 0 <= dropped < len(steps), (case.name, dropped)
        foil = folder / f"{case.name}-without-{dropped}.plan"
        kept = [s for i, s in enumerate(steps) if i != dropped]
        foil.write_text(
            f"; {case.name}: the robot plan without step {dropped}\n" + "\n".join(kept) + "\n"
        )
        foils.append(foil)
    return foils


def arguments(case: Case, root: Path, foils: list[Path]) -> list[str]:
    return [
        "explain",
        str(root / case.domain / "domain.pddl"),
        str(root / case.domain / f"{case.problem}.pddl"),
        *(str(f) for f in foils),
        "--plan",
        str(PLANS / case.domain / f"{case.problem}.plan"),
        *case.options,
        "--json",
    ]


def _normalise(value: Any, replacements: list[tuple[str, str]]) -> Any:
    if isinstance(value, str):
        for old, new in replacements:
            value = value.replace(old, new)
        return value
    if isinstance(value, list):
        return [_normalise(v, replacements) for v in value]
    if isinstance(value, dict):
        return {k: _normalise(v, replacements) for k, v in value.items() if k not in VOLATILE}
    return value


def run_case(case: Case, root: Path, folder: Path) -> tuple[int, dict[str, Any]]:
    """Exit code and normalised JSON document of one case; foils are written to ``folder``."""
    foils = write_foils(case, folder)
    result = CliRunner().invoke(cli, arguments(case, root, foils))
    if result.exception is not None and not isinstance(result.exception, SystemExit):
        raise result.exception
    document = json.loads(result.stdout)
    # longest first, so that a folder inside another is replaced before its parent
    replacements = sorted(
        [(str(root), "$IPC"), (str(folder), "$FOILS"), (str(REPO), "$REPO")],
        key=lambda r: -len(r[0]),
    )
    return result.exit_code, _normalise(document, replacements)


def golden_path(case: Case) -> Path:
    return GOLDEN / f"{case.name}.json"


def golden_text(exit_code: int, document: dict[str, Any]) -> str:
    return json.dumps({"exit_code": exit_code, "output": document}, indent=2) + "\n"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--update", action="store_true", help="rewrite the golden files")
    args = parser.parse_args()
    root = benchmarks_root()
    if not (root / "rovers" / "domain.pddl").is_file():
        print(f"IPC benchmarks not found at {root} (set HELM_BENCHMARKS)", file=sys.stderr)
        return 2
    import tempfile

    differ = 0
    with tempfile.TemporaryDirectory() as tmp:
        for case in CASES:
            text = golden_text(*run_case(case, root, Path(tmp)))
            path = golden_path(case)
            old = path.read_text(encoding="utf-8") if path.is_file() else None
            if old == text:
                print(f"same     {path.name}")
                continue
            differ += 1
            if args.update:
                path.write_text(text, encoding="utf-8")
                print(f"written  {path.name}")
            else:
                print(f"{'differs' if old else 'missing'}  {path.name}")
    return 0 if args.update or not differ else 1


if __name__ == "__main__":
    sys.exit(main())
