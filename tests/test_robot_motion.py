"""Tests for robot.motion: targets become checked, timed trajectories, or typed failures."""

from __future__ import annotations

import numpy as np
from robot_fixtures import DOWN, SITE, arm

from robot.clearance import Box
from robot.ik import POSITION_TOL_M
from robot.model import RexArm
from robot.motion import MotionFailure, MotionPlan, ToolTarget, plan_motion

__all__ = ["arm"]
HOLE = Box((0.2, 0.2, -0.6), (0.6, 0.6, 0.0), "hole")
PIPE = Box((0.0, 0.9, -1.3), (1.524, 1.0, -1.2), "target", 0.0)


def _into_hole(arm: RexArm) -> MotionPlan:
    plan = plan_motion(
        arm,
        "primary",
        arm.q_stow,
        [ToolTarget((0.3, 0.3, -0.1), DOWN), ToolTarget((0.3, 0.3, -0.55), DOWN)],
        [PIPE],
        [HOLE],
        SITE,
    )
    assert isinstance(plan, MotionPlan), plan
    return plan


def test_plan_reaches_each_target_in_real_seconds(arm: RexArm) -> None:
    """A plan ends at the last target, lasts seconds, and keeps its clearance to the pipe."""
    plan = _into_hole(arm)
    tip = arm.tool_position(plan.q_end, "primary")
    assert np.linalg.norm(tip - (0.3, 0.3, -0.55)) < POSITION_TOL_M  # the IK's own tolerance
    assert 1.0 < plan.duration_s < 60.0
    assert plan.closest_pair[1] == "target" and plan.min_clearance_m > 0.5
    np.testing.assert_allclose(plan.trajectory.sample(plan.duration_s), plan.q_end, atol=1e-9)


def test_straight_path_through_a_known_object_is_refused(arm: RexArm) -> None:
    """Cutting across a pipe between two excavated pockets is refused with the pair and a time."""
    pocket = Box((0.2, 0.6, -1.5), (0.5, 1.3, -0.9), "undercut")
    q0 = plan_motion(
        arm,
        "secondary",
        arm.q_stow,
        [ToolTarget((0.35, 0.7, -1.0), DOWN)],
        [PIPE],
        [Box((0.2, 0.6, -1.5), (0.5, 0.85, 0.0)), pocket],
        SITE,
    )
    assert isinstance(q0, MotionPlan), q0
    target = ToolTarget((0.35, 1.2, -1.25), DOWN)
    result = plan_motion(
        arm, "secondary", q0.q_end, [target], [PIPE], [pocket], SITE, allow_detour=False
    )
    assert isinstance(result, MotionFailure) and result.reason == "clearance"
    assert result.pair is not None and result.t_s is not None and result.target_index == 0


def test_unreachable_target_names_its_index(arm: RexArm) -> None:
    """A target out of reach fails as 'unreachable' with its index."""
    targets = [ToolTarget((0.5, 0.5, 0.2), DOWN), ToolTarget((9.0, 0.5, -1.0), DOWN)]
    result = plan_motion(arm, "primary", arm.q_stow, targets, [], [], SITE)
    assert isinstance(result, MotionFailure) and result.reason == "unreachable"
    assert result.target_index == 1 and "out_of_reach" in result.message


def test_transit_through_soil_detours_over_the_surface(arm: RexArm) -> None:
    """Hole to hole, the straight line cuts soil, so the plan lifts out and goes over the top."""
    start = _into_hole(arm)
    other = Box((1.0, 1.0, -0.6), (1.4, 1.4, 0.0), "hole2")
    target = [ToolTarget((1.2, 1.2, -0.5), DOWN)]
    straight = plan_motion(
        arm, "primary", start.q_end, target, [], [HOLE, other], SITE, allow_detour=False
    )
    assert isinstance(straight, MotionFailure) and straight.reason == "clearance"
    detour = plan_motion(arm, "primary", start.q_end, target, [], [HOLE, other], SITE)
    assert isinstance(detour, MotionPlan), detour
    assert len(detour.trajectory.waypoints) > 2


def test_element_motion_is_fast_and_deterministic(arm: RexArm) -> None:
    """A 3-target element move plans and, repeated, gives bit-identical trajectories."""
    start = _into_hole(arm)
    targets = [
        ToolTarget((0.3, 0.5, -0.58), DOWN),
        ToolTarget((0.5, 0.5, -0.58), DOWN),
        ToolTarget((0.5, 0.3, -0.58), DOWN),
    ]
    plans = [
        plan_motion(arm, "primary", start.q_end, targets, [PIPE], [HOLE], SITE) for _ in range(5)
    ]
    assert all(isinstance(p, MotionPlan) for p in plans)
    a, b = plans[0], plans[-1]
    assert isinstance(a, MotionPlan) and isinstance(b, MotionPlan)
    assert a.trajectory.waypoints.tobytes() == b.trajectory.waypoints.tobytes()
    assert a.duration_s == b.duration_s
