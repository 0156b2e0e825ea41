"""Tests of where else the truck could park (robot.parking): a grid facing the work, ranked."""

from __future__ import annotations

import math

from robot.clearance import Box
from robot.model import RexArm, TruckPlacement
from robot.parking import places_in, rank_places

NOW = TruckPlacement(-9.0, 0.75, 0.0)
WORK = [Box((0.0, 0.5, -0.3), (0.4, 1.0, 0.0), "work")]


def test_places_cover_the_region_each_facing_the_work_and_leave_out_where_it_is() -> None:
    """A 0.6 x 0.3 m region at 0.3 m steps: 3 x 2 places, each yawed toward the work."""
    places = places_in([(-1.5, -0.9, 0.6, 0.9)], TruckPlacement(-1.5, 0.6, 0.0), (0.2, 0.75))
    assert len(places) == 5  # six grid points, less the truck's own place
    for p in places:
        assert math.isclose(p.yaw_rad, math.radians(round(math.degrees(
            math.atan2(0.75 - p.y_m, 0.2 - p.x_m)))))
    assert (-1.5, 0.6) not in {(p.x_m, p.y_m) for p in places}


def test_only_places_within_reach_are_ranked_the_nearest_the_work_first() -> None:
    """From 9 m off nothing is reached; of the places that reach it, the nearest leads."""
    places = [NOW, TruckPlacement(-1.2, 0.75, 0.0), TruckPlacement(-0.9, 0.75, 0.0)]
    ranked = rank_places(RexArm.load, places, NOW, WORK, "scanner", "down")
    assert [r.placement for r in ranked] == places[:0:-1]
    assert ranked[0].share == 1.0 and math.isclose(ranked[0].outreach_m, math.hypot(1.1, 0.0))
    assert math.isclose(ranked[0].drive_m, 8.1)


def test_a_long_hole_is_worked_from_its_end_before_its_side() -> None:
    """A trench along x: a place off its end ranks before a nearer one beside it."""
    trench = [Box((0.0, 0.9, -0.6), (1.5, 1.1, 0.0), "trench")]
    end, side = TruckPlacement(-0.9, 1.0, 0.0), TruckPlacement(0.75, 2.3, -math.pi / 2)
    ranked = rank_places(RexArm.load, [side, end], NOW, trench, "secondary", "down")
    assert [r.placement for r in ranked] == [end, side]
    assert ranked[1].outreach_m < ranked[0].outreach_m
