"""The stretch a bench serves (issue 24): the failed piece and the deeper ones after it in its hole.

A hole is worked piece by piece from the top down, and the link that grazed the wall at one
piece grazes it a few inches deeper at the next. A bench cut for one piece at a time is cut
again for every piece (44 benches on a 5 ft probe). So the bench takes in the links' swept
volume over the whole stretch: the failed piece's grazes joined, side by side, with those of the
deepest piece ahead in the same hole (its footprint overlapping, its bottom deeper), planned as
if everything above it were dug.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

from rex_bt.behaviours.activities.base import Activity
from rex_bt.behaviours.context import RunContext
from rex_bt.interface import ToolName
from rex_bt.knowledge.decisions import Decision
from rex_bt.machine import Unworkable
from rex_bt.strategies import Piece
from robot.clearance import Box
from robot.graze import Graze

EPS_M = 1e-9


def _footprints_overlap(a: Piece, b: Piece) -> bool:
    va, vb = a.volume, b.volume
    return all(va.lo[k] < vb.hi[k] - EPS_M and vb.lo[k] < va.hi[k] - EPS_M for k in (0, 1))


def stretch_end(piece: Piece, ahead: Sequence[Piece]) -> Piece | None:
    """The deepest piece of `ahead` in `piece`'s hole (footprints overlap, bottom deeper)."""
    below = [p for p in ahead
             if p.volume.lo[2] < piece.volume.lo[2] - EPS_M and _footprints_overlap(p, piece)]
    return min(below, key=lambda p: p.volume.lo[2], default=None)


def _joined(a: Graze, b: Graze) -> Graze:
    """Two grazes on one side as one: the hull of their soil, named after the deeper link."""
    lo = tuple(min(a.soil.lo[k], b.soil.lo[k]) for k in range(3))
    hi = tuple(max(a.soil.hi[k], b.soil.hi[k]) for k in range(3))
    deeper = a if a.depth_m >= b.depth_m else b
    soil = Box((lo[0], lo[1], lo[2]), (hi[0], hi[1], hi[2]), f"{deeper.link} graze")
    return Graze(deeper.link, soil, a.outside_site or b.outside_site,
                 max(a.depth_m, b.depth_m), a.side)


def over_stretch(grazes: Sequence[Graze], deeper: Sequence[Graze]) -> tuple[Graze, ...]:
    """The grazes of a piece joined, side by side, with those of the stretch's deepest piece."""
    by_side = {g.side: g for g in grazes}
    for g in deeper:
        by_side[g.side] = _joined(by_side[g.side], g) if g.side in by_side else g
    return tuple(sorted(by_side.values(), key=lambda g: -g.depth_m))


def stretch_grazes(piece: Piece, failed: Unworkable, ahead: Sequence[Piece],
                   probe: Callable[[Piece], Unworkable | None]) -> tuple[Graze, ...]:
    """The soil the links meet working `piece` and the rest of its hole (`probe` plans one)."""
    end = stretch_end(piece, ahead)
    deeper = probe(end) if end is not None else None
    return failed.grazes if deeper is None else over_stretch(failed.grazes, deeper.grazes)


def probe(ctx: RunContext, work: Activity, tool: ToolName,
          decision: Decision) -> Callable[[Piece], Unworkable | None]:
    """Why the machine could not work a piece now (None: it could): only plans, moves nothing."""

    def unworkable(piece: Piece) -> Unworkable | None:
        machine = ctx.machine
        q, free = machine.q, machine.free_space
        try:
            prepared = work.prepare(ctx, tool, piece, decision)
        finally:
            machine.q, machine.free_space = q, free
        return prepared if isinstance(prepared, Unworkable) else None

    return unworkable
