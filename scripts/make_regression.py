#!/usr/bin/env python3
"""Rebuild the CI regression set in ``tests/data/regression/`` (``batch --expect``).

Three problems per IPC domain (those with stored robot plans in ``tests/data/plans``), a seeded
random half of the predicates as ℙ, and two foils per problem made by ``helm-cli foils``
(``perturb`` generator: no planner needed, byte-identical for the same seed). The manifest has
one line with ``|F| = 1`` (the first foil) and one with ``|F| = 2`` (both) per problem; the
benchmark files are named ``$HELM_BENCHMARKS/...``, so nothing from the IPC collection is
copied. The expected results are written by ``helm-cli batch --write-expected``.

Run from anywhere, after checking that a change of results is intended::

    .venv/bin/python scripts/make_regression.py            # foils, manifest and expected file
    .venv/bin/python scripts/make_regression.py --check    # only: does the run match?
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
OUT = REPO / "tests" / "data" / "regression"
PLANS = Path("tests") / "data" / "plans"  # relative, so that foil headers do not name this clone
SEED = 1
PROBLEMS = {
    "barman": ("pfile01-001", "pfile01-002", "pfile01-003"),
    "rovers": ("p01", "p02", "p03"),
    "satellite": ("p01-pfile1", "p02-pfile2", "p03-pfile3"),
    "sokoban": ("p01", "p02", "p03"),
    "woodworking": ("p01", "p02", "p03"),
}


def helm(*args: str, env: dict[str, str]) -> subprocess.CompletedProcess[str]:
    command = [sys.executable, "-m", "helm_cli", *args]
    return subprocess.run(command, cwd=REPO, env=env, capture_output=True, text=True, check=False)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="compare only, write nothing")
    args = parser.parse_args()
    default = REPO.parent / "shared" / "benchmarks" / "ipc"
    root = Path(os.environ.get("HELM_BENCHMARKS", default)).resolve()
    if not (root / "rovers" / "domain.pddl").is_file():
        print(f"IPC benchmarks not found at {root} (set HELM_BENCHMARKS)", file=sys.stderr)
        return 2
    env = {**os.environ, "HELM_BENCHMARKS": str(root), "PYTHONHASHSEED": "0"}
    manifest, expected = OUT / "manifest.jsonl", OUT / "expected.jsonl"
    if args.check:
        done = helm("batch", str(manifest), "--expect", str(expected), "-o", os.devnull, env=env)
        print(done.stderr, end="")
        return done.returncode
    shutil.rmtree(OUT / "foils", ignore_errors=True)
    lines = []
    for domain, problems in PROBLEMS.items():
        for problem in problems:
            name = f"{domain}-{problem}"
            folder = OUT / "foils" / name
            made = helm(
                "foils",
                str(root / domain / "domain.pddl"),
                str(root / domain / f"{problem}.pddl"),
                "--plan",
                str(PLANS / domain / f"{problem}.plan"),
                "--abstract-random",
                "0.5",
                "--seed",
                str(SEED),
                "-n",
                "2",
                "--generator",
                "perturb",
                "--out",
                str(folder.relative_to(REPO)),
                env=env,
            )
            if made.returncode != 0:
                print(f"{name}: helm-cli foils failed:\n{made.stderr}", file=sys.stderr)
                return 1
            foils = [f"foils/{name}/{f.name}" for f in sorted(folder.glob("*.plan"))]
            for count in (1, 2):
                lines.append(
                    {
                        "id": f"{name}-F{count}",
                        "domain": f"$HELM_BENCHMARKS/{domain}/domain.pddl",
                        "problem": f"$HELM_BENCHMARKS/{domain}/{problem}.pddl",
                        "plan": f"../plans/{domain}/{problem}.plan",
                        "foils": foils[:count],
                        "abstract_random": 0.5,
                        "seed": SEED,
                    }
                )
    manifest.write_text("".join(json.dumps(line) + "\n" for line in lines), encoding="utf-8")
    done = helm(
        "batch", str(manifest), "--write-expected", str(expected), "-o", os.devnull, env=env
    )
    print(done.stderr, end="")
    return done.returncode


if __name__ == "__main__":
    sys.exit(main())
