"""Clearance edges: a site's first soil query subtracts every free box; obstacles outrank soil."""

from __future__ import annotations

import uuid

import numpy as np
import pytest
from robot_fixtures import DOWN, SITE, arm

from robot.clearance import Box, ClearanceChecker, soil_boxes
from robot.ik import ToolIk
from robot.model import RexArm

__all__ = ["arm"]


def _never_seen_site() -> Box:
    """The paper's site under a new name, so no earlier query of it is cached (in this process)."""
    return Box(SITE.lo, SITE.hi, f"site-{uuid.uuid4()}")


def test_the_first_soil_query_of_a_site_subtracts_every_free_box() -> None:
    """On a site's first query, soil plus the two free boxes is the slab, none overlapping."""
    site = _never_seen_site()
    free = (Box((0.2, 0.2, -0.6), (0.6, 0.6, 0.0)), Box((0.8, 0.8, -0.6), (1.2, 1.2, 0.0)))
    soil = soil_boxes(site, free)
    for s in soil:
        for f in free:
            overlap = np.minimum(s.hi, f.hi) - np.maximum(s.lo, f.lo)
            assert np.any(overlap <= 1e-12), (s, f)
    (slab,) = soil_boxes(_never_seen_site(), ())
    free_m3 = sum(f.volume_m3 for f in free)
    assert sum(b.volume_m3 for b in soil) == pytest.approx(slab.volume_m3 - free_m3, rel=1e-12)


def test_a_tool_in_a_free_box_of_a_new_site_is_clear(arm: RexArm) -> None:
    """The auger's shank inside the first free box of a never-checked site is not in soil."""
    res = ToolIk(arm).solve("primary", np.array([0.4, 0.4, -0.5]), np.array(DOWN), arm.q_stow)
    assert res.converged
    hole = Box((0.2, 0.2, -0.6), (0.6, 0.6, 0.0), "hole")
    assert ClearanceChecker(arm, "primary", [], [hole], _never_seen_site()).check(res.q).ok


def test_a_pose_breaking_the_obstacle_and_soil_rules_reports_the_obstacle(arm: RexArm) -> None:
    """With the shank in soil and a pipe inside the cutter's tolerance, the pipe is reported."""
    tcp = np.array([0.7, 0.7, -0.6])
    res = ToolIk(arm).solve("primary", tcp, np.array(DOWN), arm.q_stow)
    assert res.converged
    pipe = Box((0.5, 0.5, -0.8), (0.9, 0.9, -0.7), "pipe", tolerance_m=0.15)
    alone = ClearanceChecker(arm, "primary", [], [], SITE).check(res.q)
    assert alone.violation is not None and alone.violation.kind == "soil"
    report = ClearanceChecker(arm, "primary", [pipe], [], SITE).check(res.q)
    assert report.violation is not None and report.violation.kind == "obstacle"
    assert report.violation.pair == ("primary_cutter", "pipe")
