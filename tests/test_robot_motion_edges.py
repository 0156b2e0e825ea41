"""Motion planning at its edges: a 1 cm move is checked, slide slack, a leaning tool's detour."""

from __future__ import annotations

import math

import numpy as np
from robot_fixtures import DOWN, SITE, arm

from robot.clearance import Box
from robot.ik import AXIS_TOL_RAD, POSITION_TOL_M
from robot.model import RexArm
from robot.motion import (
    MAX_STEP_M,
    MotionFailure,
    MotionPlan,
    ToolTarget,
    plan_motion,
)
from robot.motion_ways import TILT_STEP_RAD, tilted_axes

__all__ = ["arm"]
# A rock under (0.3, 0.3) whose 0.305 m tolerance reaches 0.205 m above the ground.
ROCK = Box((0.2, 0.2, -0.3), (0.4, 0.4, -0.1), "rock", 0.305)
HOLE = Box((0.2, 0.2, -0.6), (0.6, 0.6, 0.0), "hole")
HOLE_2 = Box((1.0, 1.0, -0.6), (1.4, 1.4, 0.0), "hole2")
LEAN = (math.sin(math.radians(10.0)), 0.0, -math.cos(math.radians(10.0)))  # 10 deg toward +x


def _above_the_rock(arm: RexArm) -> MotionPlan:
    """The auger plumb 0.21 m above the ground over the rock, 0.31 m from it (clear)."""
    plan = plan_motion(arm, "primary", arm.q_stow, [ToolTarget((0.3, 0.3, 0.21), DOWN)], [ROCK],
                       [], SITE)
    assert isinstance(plan, MotionPlan), plan
    return plan


def test_a_one_cm_move_into_a_tolerance_zone_is_refused(arm: RexArm) -> None:
    """Lowering the auger 1 cm to 0.30 m from a rock that needs 0.305 m breaks the rule."""
    start = _above_the_rock(arm)
    result = plan_motion(arm, "primary", start.q_end, [ToolTarget((0.3, 0.3, 0.2), DOWN)],
                         [ROCK], [], SITE)
    assert isinstance(result, MotionFailure) and result.reason == "clearance"
    assert result.pair == ("primary_cutter", "rock")


def test_a_blocked_target_plans_within_its_slide_slack(arm: RexArm) -> None:
    """A point 2 cm into the rock's zone, allowed to slide 2 cm in z, ends 2 cm higher, clear."""
    start = _above_the_rock(arm)
    target = ToolTarget((0.3, 0.3, 0.2), DOWN, slide_m=(0.0, 0.0, 0.02))
    plan = plan_motion(arm, "primary", start.q_end, [target], [ROCK], [], SITE)
    assert isinstance(plan, MotionPlan), plan
    tip = arm.tool_position(plan.q_end, "primary")
    assert np.linalg.norm(tip - (0.3, 0.3, 0.22)) < POSITION_TOL_M
    assert plan.min_clearance_m >= ROCK.tolerance_m
    # the trajectory goes where the plan says it ends: the slid target is its last waypoint
    np.testing.assert_array_equal(plan.trajectory.waypoints[-1], plan.q_end)
    np.testing.assert_allclose(plan.trajectory.sample(plan.duration_s), plan.q_end, atol=1e-9)


def _leaning_in_the_hole(arm: RexArm) -> MotionPlan:
    """The auger 0.3 m down in the first hole, leaning 10 deg off plumb."""
    plan = plan_motion(arm, "primary", arm.q_stow,
                       [ToolTarget((0.4, 0.4, -0.1), DOWN), ToolTarget((0.4, 0.4, -0.3), LEAN)],
                       [], [HOLE], SITE)
    assert isinstance(plan, MotionPlan), plan
    return plan


def test_a_leaning_tool_leaves_its_bore_along_its_own_axis(arm: RexArm) -> None:
    """Hole to hole, the detour's first waypoint lies on the line back along the leaning axis."""
    start = _leaning_in_the_hole(arm)
    target = [ToolTarget((1.2, 1.2, -0.3), DOWN)]
    detour = plan_motion(arm, "primary", start.q_end, target, [], [HOLE, HOLE_2], SITE)
    assert isinstance(detour, MotionPlan), detour
    p_a = arm.tool_position(start.q_end, "primary")
    axis = np.asarray(LEAN)
    first = arm.tool_position(detour.trajectory.waypoints[1], "primary") - p_a
    off_line = first - (first @ axis) * axis
    assert np.linalg.norm(off_line) < 2 * POSITION_TOL_M  # both ends solved to 0.5 mm
    assert first @ axis < 0.0  # backwards, up out of the bore


def test_a_detour_counts_the_samples_of_every_leg(arm: RexArm) -> None:
    """A detour's clearance samples are at least its tool travel over the sample spacing."""
    start = _leaning_in_the_hole(arm)
    detour = plan_motion(arm, "primary", start.q_end, [ToolTarget((1.2, 1.2, -0.3), DOWN)], [],
                         [HOLE, HOLE_2], SITE)
    assert isinstance(detour, MotionPlan), detour
    tips = np.array([arm.tool_position(q, "primary") for q in detour.trajectory.waypoints])
    travel_m = float(np.linalg.norm(np.diff(tips, axis=0), axis=1).sum())
    assert travel_m > 1.5  # up out of the hole, across and down again
    assert detour.samples >= travel_m / MAX_STEP_M


def test_a_one_degree_axis_tolerance_is_one_tilt_step(arm: RexArm) -> None:
    """The far-wall auger pass that needs about 1 deg off plumb plans with exactly 1 deg allowed.

    With nothing buried its plan reports no closest pair and infinite clearance; unblended, no
    waypoint is passed moving.
    """
    from test_robot_approach import FAR_CORNER

    targets = [ToolTarget(p, DOWN, math.radians(1.0)) for p in FAR_CORNER["targets"]]
    plan = plan_motion(arm, "primary", np.array(FAR_CORNER["q"]), targets, [],
                       FAR_CORNER["free"], SITE)
    assert isinstance(plan, MotionPlan), plan
    tilt = math.degrees(math.acos(-float(arm.tool_axis(plan.q_end, "primary")[2])))
    assert abs(tilt - 1.0) < math.degrees(AXIS_TOL_RAD)
    assert plan.min_clearance_m == math.inf and plan.closest_pair == ("", "")
    assert plan.vias == plan.vias_blended == 0  # vias are counted when blending is asked for


def test_tilted_axes_turn_the_axis_by_whole_steps_first_in_the_arm_plane(arm: RexArm) -> None:
    """Each variant is a unit axis whole steps off the target's, plumb or oblique.

    When the target's axis lies in the vertical plane through the slew axis and the target, the
    first two tilts stay in that plane (they move the wrist toward or away from the truck).
    """
    slew = arm.model.jointPlacements[1].translation
    for axis in (DOWN, LEAN, (0.5, 0.5, -0.7071067811865476), (0.0, 1.0, 0.0)):
        target = ToolTarget((0.9, 0.4, -0.3), axis, math.radians(3.0))
        a = np.asarray(axis) / np.linalg.norm(axis)
        tilted = tilted_axes(arm, target)
        assert len(tilted) == 3 * 4
        for k, t in enumerate(tilted):
            tv = np.asarray(t)
            assert abs(np.linalg.norm(tv) - 1.0) < 1e-12
            angle = math.acos(min(1.0, float(tv @ a)))
            assert abs(angle - (k // 4 + 1) * TILT_STEP_RAD) < 1e-9, (axis, k)
        radial = np.asarray(target.position_m) - slew
        plane_normal = np.cross(radial * (1.0, 1.0, 0.0), (0.0, 0.0, 1.0))
        if abs(a @ plane_normal) < 1e-9 * np.linalg.norm(plane_normal):  # a in that plane
            for t in tilted[:2]:
                assert abs(np.asarray(t) @ plane_normal) < 1e-9 * np.linalg.norm(plane_normal)
