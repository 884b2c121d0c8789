"""`helm-cli foils` results as text and JSON."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from helm_cli.compiling.compiled import CompiledTask
from helm_cli.foils.generate import FoilGeneration


def foils_json(
    generation: FoilGeneration,
    compiled: CompiledTask,
    paths: Sequence[Path],
    *,
    domain: str,
    problem: str,
    semantics: str,
    robot_plan: str | None,
) -> dict[str, Any]:
    names = compiled.predicate_names
    return {
        "schema": "helm-cli/foils/1",
        "domain": domain,
        "problem": problem,
        "semantics": semantics,
        "robot_plan": robot_plan,
        "generator": generation.generator,
        "seed": generation.seed,
        "node": {"name": generation.node_label, "unknown": list(names(generation.node))},
        "requested": generation.requested,
        "kept": generation.kept,
        "tried": generation.tried,
        "rejected": {
            "valid_in_concrete": generation.valid_in_concrete,
            "invalid_in_node": generation.invalid_at_node,
            "undecided": generation.undecided,
            "duplicates": generation.duplicates,
        },
        "status": generation.status.value,
        "planner_runs": dict(generation.planner_runs),
        "foils": [
            {
                "file": str(path),
                "index": foil.index,
                "generator": foil.generator,
                "operation": foil.operation,
                "source": foil.source,
                "made_in": list(names(foil.node)),
                "length": len(foil.steps),
                "reason": foil.concrete_reason,
            }
            for foil, path in zip(generation.foils, paths, strict=True)
        ],
        "seconds": round(generation.seconds, 3),
    }


def foils_text(generation: FoilGeneration, paths: Sequence[Path], out_dir: str) -> str:
    g = generation
    lines = [f"wrote {g.kept} of {g.requested} foils to {out_dir}"]
    for foil, path in zip(g.foils, paths, strict=True):
        lines.append(
            f"  {path.name}: {foil.generator} {foil.operation}, {len(foil.steps)} steps; "
            f"{foil.source}"
        )
    lines.append(
        f"candidates: {g.tried} tried, {g.kept} kept; rejected: {g.valid_in_concrete} valid in "
        f"the robot's model, {g.invalid_at_node} invalid in node {g.node_label}, "
        f"{g.undecided} undecided; {g.duplicates} duplicates skipped"
    )
    if g.planner_runs:
        runs = ", ".join(f"{count} {status}" for status, count in g.planner_runs)
        lines.append(f"planner runs (abstract plans): {runs}")
    if g.planner_timeouts:
        lines.append(
            "note: planner runs hit --abstract-timeout; on a slower machine other runs may too, "
            "and then the foils differ"
        )
    lines.append(f"generator {g.generator}, seed {g.seed}; {g.seconds:.2f} s")
    if g.kept < g.requested:
        lines.append(f"found only {g.kept} of {g.requested} foils: the candidates ran out")
    return "\n".join(lines)
