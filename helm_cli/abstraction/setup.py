"""Command-line choices → a lattice and checked foils; shared by lattice, abstract and explain."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from helm_cli.abstraction.consistency import Foil
from helm_cli.abstraction.lattice import Lattice, complete_lattice, read_lattice
from helm_cli.abstraction.predicates import choose_abstractable
from helm_cli.compiling.compiled import CompiledTask, compile_plan_file
from helm_cli.errors import OptionError


@dataclass(frozen=True)
class LatticeChoice:
    """ℙ options (at most one) or a custom lattice file."""

    abstract: str | None = None
    abstract_file: str | None = None
    abstract_random: float | None = None
    seed: int | None = None  # only with abstract_random; 0 when not given
    lattice_file: str | None = None


def build_lattice(compiled: CompiledTask, choice: LatticeChoice) -> Lattice:
    domain = compiled.task.domain
    if choice.lattice_file is not None:
        if any(
            x is not None for x in (choice.abstract, choice.abstract_file, choice.abstract_random)
        ):
            raise OptionError(
                "--lattice defines ℙ itself; do not combine it with --abstract options",
                None,
                "drop one of them",
            )
        return read_lattice(choice.lattice_file, domain, compiled)
    if choice.seed is not None and choice.abstract_random is None:
        raise OptionError(
            "--seed only applies to --abstract-random", None, "add --abstract-random FRACTION"
        )
    names = choose_abstractable(
        domain, choice.abstract, choice.abstract_file, choice.abstract_random, choice.seed or 0
    )
    return complete_lattice(compiled, names)


def load_foils(compiled: CompiledTask, paths: Sequence[str]) -> tuple[Foil, ...]:
    """Read and compile every foil before any check, so all atoms are interned up front."""
    return tuple(Foil(path, compile_plan_file(compiled, path)[0]) for path in paths)
