"""Tests of robot.graze: the soil an arm link passes through, grouped by side of the opening."""

from __future__ import annotations

import numpy as np
from robot_fixtures import DOWN, SITE, arm

from robot.clearance import Box
from robot.graze import GRAZING_LINKS, _sides, swept_grazes
from robot.model import RexArm
from robot.motion_ways import ToolTarget, solve_target

__all__ = ["arm"]


def _deep_q(arm: RexArm) -> np.ndarray:
    """The air knife plumb 1.2 m down at (0.6, 0.6): its lance is below the ground."""
    q, why = solve_target(arm, "secondary", ToolTarget((0.6, 0.6, -1.2), DOWN), arm.q_stow)
    assert why == ""
    return q


def test_a_link_in_soil_beside_a_narrow_hole_is_found_on_its_side(arm: RexArm) -> None:
    """In a 4 cm hole the lance below the ground meets soil; a hole holding it meets none."""
    q = _deep_q(arm)
    narrow = Box((0.58, 0.58, -1.3), (0.62, 0.62, 0.0), "hole")
    links = (*GRAZING_LINKS, "secondary")
    found = swept_grazes(arm, "secondary", [q, q], [narrow], SITE, narrow, links)
    assert found and all(g.soil.hi[2] <= 1e-9 for g in found)
    assert {g.side for g in found} <= {"-x", "+x", "-y", "+y"}
    assert max(g.depth_m for g in found) > 0.1
    wide = Box((-0.5, -0.5, -1.4), (1.7, 1.7, 0.0), "wide")
    assert swept_grazes(arm, "secondary", [q, q], [wide], SITE, narrow, links) == ()


def test_each_point_takes_the_side_it_lies_farthest_out_on_and_ties_go_by_name() -> None:
    """Each point takes its farthest-out side; equal gaps go to the larger name, as max() did."""
    around = Box((0.0, 0.0, -1.0), (1.0, 1.0, 0.0), "opening")
    points = np.array([
        [-0.2, 0.5, 0.0], [1.3, 0.5, 0.0], [0.5, -0.1, 0.0], [0.5, 1.4, 0.0],  # one side out
        [0.5, 0.5, -0.5],  # over the opening
        [-0.25, -0.25, 0.0], [1.25, 1.25, 0.0], [-0.25, 1.25, 0.0], [1.25, -0.25, 0.0],  # ties
        [-0.3, -0.1, 0.0],  # beyond two sides: the farther one
    ])
    assert list(_sides(points, around)) == [
        "-x", "+x", "-y", "+y", "over", "-y", "+y", "-x", "-y", "-x"]


def test_free_boxes_away_from_the_links_leave_the_grazes_as_they_were(arm: RexArm) -> None:
    """Dug boxes nowhere near the arm do not change which soil its links meet."""
    q = _deep_q(arm)
    narrow = Box((0.58, 0.58, -1.3), (0.62, 0.62, 0.0), "hole")
    links = (*GRAZING_LINKS, "secondary")
    far = [Box((x, 3.0, -1.0), (x + 0.2, 3.2, 0.0), "far") for x in np.arange(0.0, 3.0, 0.25)]
    alone = swept_grazes(arm, "secondary", [q, q], [narrow], SITE, narrow, links)
    crowded = swept_grazes(arm, "secondary", [q, q], [*far, narrow, *far], SITE, narrow, links)
    assert crowded == alone
