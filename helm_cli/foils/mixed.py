"""The ``mixed`` generator's order: one candidate from each stream in turn.

Perturbations are cheap and abstract plans cost a planner run each, so a strict alternation
keeps both kinds of foil in the result while the planner is called about as often as there are
perturbations checked. When one stream ends the other continues alone.
"""

from __future__ import annotations

from collections.abc import Iterator

from helm_cli.foils.candidates import Candidate


def interleave(*streams: Iterator[Candidate]) -> Iterator[Candidate]:
    live = list(streams)
    while live:
        for stream in list(live):
            candidate = next(stream, None)
            if candidate is None:
                live.remove(stream)
            else:
                yield candidate
