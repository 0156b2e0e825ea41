"""The auger's share of a piece over the risk budget (issue 29): its top, as deep as fits.

A trench layer's strike risk grows with depth (the scans saw less deep down, and deeper lines
are met by more of it), so a piece over the per-site budget need not go to the air knife whole:
the auger takes the deepest top slab of it that keeps the run's predicted risk within the
budget, the air knife the rest beneath. On seed 21's random realistic worlds, the top half of
an over-budget layer carries a third to a half of its rate. Working top-down, the auger's slab
is charged before the knife's part is dug: the slab's rate is counted with nothing below it
revealed, as it will be worked.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from rex_bt.knowledge.risk import GRID_STEP_M, Look, StrikeRisk
from rex_bt.world.geometry import Cuboid

MIN_SLAB_M = 2 * GRID_STEP_M  # neither share thinner than this (2 in): not worth a command [m]


def chance(rate: float) -> float:
    """The chance of at least one strike at this expected number of them (Poisson)."""
    return -math.expm1(-rate) if rate > 0.0 else 0.0


def top_within_budget(risk: StrikeRisk, volume: Cuboid, known: Sequence[Cuboid],
                      dug: Sequence[Cuboid], looks: Sequence[Look], budget: float,
                      ) -> Cuboid | None:
    """The deepest top slab of `volume` whose rate keeps the run's risk within `budget`.

    On a grid of `GRID_STEP_M` from the top, by bisection (the rate never falls as the slab
    deepens). None when no slab of at least `MIN_SLAB_M` fits, or when what would be left
    beneath is thinner than that.
    """
    top_z, depth_m = volume.hi[2], volume.size[2]
    steps = math.floor((depth_m - MIN_SLAB_M) / GRID_STEP_M + 1e-9)  # the deepest cut leaves
    lo, hi = math.ceil(MIN_SLAB_M / GRID_STEP_M - 1e-9), steps  # MIN_SLAB_M beneath it

    def slab(k: int) -> Cuboid:
        return volume.with_face(2, 0, top_z - k * GRID_STEP_M)

    def fits(k: int) -> bool:
        return chance(risk.rate + risk.command_rate(slab(k), known, dug, looks)) <= budget

    if hi < lo or not fits(lo):
        return None
    while lo < hi:  # invariant: slab(lo) fits
        mid = (lo + hi + 1) // 2
        if fits(mid):
            lo = mid
        else:
            hi = mid - 1
    return slab(lo)
