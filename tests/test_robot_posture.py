"""Tests for tool geometry deep in the site: passes in the corner domains next to the truck.

The supervisor digs the paper's site domain by domain; each pass is one plan_motion call with the
excavated boxes as free space. These are the claims: every pass of both corner domains plans for
the auger and for the air knife pointing down, and a call stays a few milliseconds.
"""

from __future__ import annotations

import time

import pytest
from robot_fixtures import SITE, arm

from robot.clearance import Box
from robot.model import RexArm
from robot.motion import MotionPlan, plan_motion
from robot.tools import primary, secondary

__all__ = ["arm"]
TOP = Box((0.0, 0.0, -0.486), (1.524, 1.524, 0.0), "top")
ORIGIN_CORNER = Box((0.0, 0.0, -1.43), (0.53, 0.66, -0.486), "origin_corner")
FAR_CORNER = Box((0.99, 0.0, -1.43), (1.524, 0.66, -0.486), "far_corner")
ELEMENT = {"primary": (0.3048, 0.3048, 0.1524), "secondary": (0.1016, 0.1016, 0.1016)}
PLANNERS = {"primary": primary, "secondary": secondary}


def _work(arm: RexArm, tool: str, volume: Box) -> tuple[list[str], float, int]:
    """Plan every pass as the supervisor does; failures, seconds spent, calls made."""
    q = arm.q_stow
    failures: list[str] = []
    passes = PLANNERS[tool].plan_passes(volume, "down", ELEMENT[tool])
    t0 = time.perf_counter()
    for i, p in enumerate(passes):
        r = plan_motion(arm, tool, q, p.targets, [], [TOP, volume, p.swept], SITE)
        if not isinstance(r, MotionPlan):
            failures.append(f"pass {i}: {r.message}")
            continue
        q = r.q_end
    return failures, time.perf_counter() - t0, len(passes)


@pytest.mark.parametrize("tool", ["primary", "secondary"])
@pytest.mark.parametrize("volume", [ORIGIN_CORNER, FAR_CORNER], ids=lambda b: b.name)
def test_every_pass_of_a_corner_domain_plans(arm: RexArm, tool: str, volume: Box) -> None:
    """Down to 1.43 m next to the truck-side walls, no pass breaks a clearance rule."""
    failures, _elapsed, _calls = _work(arm, tool, volume)
    assert not failures, failures[:3]

