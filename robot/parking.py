"""Where else the truck could park: places in a region, ranked by the reach map (issue 24).

The places lie on a grid over each rectangle of the region, each facing the work; the reach map
(`robot.reach.reach_share`) says what share of the work the tool reaches from each. Kinematic
reach only: whether the arm's links then keep the soil rule is the motion planner's to say.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from robot.clearance import Box
from robot.model import RexArm, TruckPlacement
from robot.reach import reach_share

PARK_STEP_M = 0.3  # spacing of the places tried over a region [m]
MIN_MOVE_M = 0.1  # a place nearer than this to where the truck is now is no move [m]
Rect = tuple[float, float, float, float]  # x_lo, x_hi, y_lo, y_hi in the site frame [m]


@dataclass(frozen=True)
class ParkingPlace:
    """A place the truck could park, and how well its arm reaches the work from there."""

    placement: TruckPlacement
    share: float  # the share of the work's cells the tool reaches from here
    outreach_m: float  # horizontal distance from the slew axis to the work's centre [m]
    drive_m: float  # how far the base moves to get here [m]


def _axis(lo: float, hi: float, step_m: float) -> np.ndarray:
    n = max(1, math.ceil((hi - lo) / step_m - 1e-9))
    return np.linspace(lo, hi, n + 1) if hi > lo else np.array([lo])


def places_in(regions: Sequence[Rect], now: TruckPlacement, work_xy_m: tuple[float, float],
              step_m: float = PARK_STEP_M) -> list[TruckPlacement]:
    """Grid places over `regions`, each yawed to face the work (whole degrees); not `now`.

    Args:
        regions: the rectangles the truck may park in, (x_lo, x_hi, y_lo, y_hi) [m].
        now: where the truck is parked; places nearer than `MIN_MOVE_M` are left out.
        work_xy_m: the work's centre in the site frame, which each place faces [m].
        step_m: the grid's spacing [m].

    Returns:
        The candidate placements, region by region, x then y.
    """
    out = []
    for x_lo, x_hi, y_lo, y_hi in regions:
        for x in _axis(x_lo, x_hi, step_m):
            for y in _axis(y_lo, y_hi, step_m):
                if math.hypot(x - now.x_m, y - now.y_m) < MIN_MOVE_M:
                    continue
                yaw = math.atan2(work_xy_m[1] - y, work_xy_m[0] - x)
                out.append(TruckPlacement(round(float(x), 4), round(float(y), 4),
                                          math.radians(round(math.degrees(yaw)))))
    return out


def misalignment_deg(place: TruckPlacement, lo: np.ndarray, hi: np.ndarray) -> float:
    """The angle [deg, 0..90] between the arm's bearing to the work and the work's long side.

    A hole is worked best along its length: the arm's links then come down the opening's long
    way, not across its narrow one.

    Args:
        place: the truck's placement.
        lo: the work's low corner in the site frame [m].
        hi: its high corner [m].

    Returns:
        The angle [deg], 0 when the arm looks along the work's long side.
    """
    centre = (lo + hi) / 2
    bearing = math.atan2(centre[1] - place.y_m, centre[0] - place.x_m)
    long_axis = 0.0 if hi[0] - lo[0] >= hi[1] - lo[1] else math.pi / 2
    off = abs(math.degrees(bearing - long_axis)) % 180.0
    return min(off, 180.0 - off)


def rank_places(arm_at: Callable[[TruckPlacement], RexArm], places: Sequence[TruckPlacement],
                now: TruckPlacement, work: Sequence[Box], tool: str, heading: str,
                resolution_m: float = 0.1) -> list[ParkingPlace]:
    """The places from which the tool reaches all of `work`, best first.

    Best: along the work's long side (in 15 deg steps), then nearest the work (the arm reaches
    it more steeply, less of itself out over the hole), then the shorter drive.

    Args:
        arm_at: the arm model with its base at a placement.
        places: the candidate placements (`places_in`).
        now: where the truck is parked now (for the drive's length).
        work: the boxes the tool must reach, site frame.
        tool: the tool that works them.
        heading: the way the tool advances ("down", "+x", ...).
        resolution_m: the reach map's cell size [m].

    Returns:
        The places that reach every cell of the work, best first.
    """
    lo = np.min([b.lo for b in work], axis=0)
    hi = np.max([b.hi for b in work], axis=0)
    centre = (lo + hi) / 2
    ranked = []
    for place in places:
        arm = arm_at(place)
        cells = reached = 0.0
        for box in work:
            share = reach_share(arm, box, tool, heading, resolution_m)
            cells += share.cells
            reached += share.share * share.cells
        if cells == 0 or reached < cells:
            continue
        ranked.append(ParkingPlace(
            place, reached / cells, math.hypot(centre[0] - place.x_m, centre[1] - place.y_m),
            math.hypot(place.x_m - now.x_m, place.y_m - now.y_m)))
    return sorted(ranked, key=lambda p: (
        int(misalignment_deg(p.placement, lo, hi) // 15.0), round(p.outreach_m, 6),
        round(p.drive_m, 6), p.placement.x_m, p.placement.y_m))
