"""The keyhole's air-knife probe (issue 24): how long it is, and what its view says.

The probe uncovers one cross-section of the target so that the rest of the air-knife trench can
be narrow. The air knife is slow: one knife element along is enough for that view, and the
auger's wider stretch around it costs the knife nothing. Where the probe's wall cut the view
off, the work order's section still says how far the hidden face can be from the seen one.
"""

from __future__ import annotations

from rex_bt.knowledge.site_frame import TargetFrame
from rex_bt.knowledge.trench import EPS_M, AugerBlock, Span
from rex_bt.world.geometry import Cuboid

LANCE_SHANK_M = 1.5  # the air knife's lance, as robot/tools/secondary.py's GEOMETRY [m]
PROBE_EDGE_M = 0.03  # a target face this close to the probe's wall may go on beyond it [m]


def probe_span(stretch: Span, length_m: float, depth_m: float = 0.0) -> Span:
    """The air knife's probe: the stretch's first `length_m` (0: the whole stretch).

    A probe reaching `depth_m` below the surface deeper than the lance's shank takes the whole
    stretch: the links above the nozzle then enter the hole, and a short slot has no room.
    """
    if length_m <= 0.0 or stretch[1] - stretch[0] <= length_m or depth_m > LANCE_SHANK_M:
        return stretch
    return (stretch[0], stretch[0] + length_m)


def probed_target(frame: TargetFrame, coarse: Cuboid, probe: Cuboid, width_m: float | None,
                  slack_m: float) -> Cuboid:
    """The target's envelope after the probe (`frame.target`), its cut-off faces widened.

    A face the probe's wall or floor cut off may lie further out: it keeps the `coarse` bound,
    unless the opposite face across was seen inside the probe and the work order gives the
    target's width across (`width_m`): then it lies at most that width plus `slack_m` from it.
    """
    new = frame.target
    lo, hi = list(new.lo), list(new.hi)
    for axis in (frame.across, 2):
        cut_lo = new.lo[axis] <= probe.lo[axis] + PROBE_EDGE_M
        cut_hi = axis != 2 and new.hi[axis] >= probe.hi[axis] - PROBE_EDGE_M
        known = width_m is not None and axis == frame.across and cut_lo != cut_hi
        reach = (width_m or 0.0) + slack_m
        if cut_lo:
            lo[axis] = min(lo[axis], max(coarse.lo[axis], new.hi[axis] - reach) if known
                           else coarse.lo[axis])
        if cut_hi:
            hi[axis] = max(hi[axis], min(coarse.hi[axis], new.lo[axis] + reach) if known
                           else coarse.hi[axis])
    return Cuboid((lo[0], lo[1], lo[2]), (hi[0], hi[1], hi[2]))


def opened_floor(blocks: list[AugerBlock], span: Span, across: Span, top_m: float) -> float:
    """How deep the auger's blocks opened the whole footprint `span` x `across` from `top_m`.

    A layer counts only where one block covers all of the footprint: a probe under soil, even
    in part, cannot start.
    """
    z = top_m
    while True:
        below = [b.z[0] for b in blocks if abs(b.z[1] - z) < EPS_M
                 and b.along[0] <= span[0] + EPS_M and span[1] <= b.along[1] + EPS_M
                 and b.across[0] <= across[0] + EPS_M and across[1] <= b.across[1] + EPS_M]
        if not below:
            return z
        z = min(below)
