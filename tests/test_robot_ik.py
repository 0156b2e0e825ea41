"""Tests for robot.ik: convergence over the site, out-of-reach reporting, full pose, determinism."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from robot_fixtures import arm, site_grid

from robot.ik import AXIS_TOL_RAD, POSITION_TOL_M, ToolIk
from robot.model import HEADINGS, RexArm

__all__ = ["arm"]


def test_ik_converges_on_a_site_grid_for_each_tool(arm: RexArm) -> None:
    """Each tool pointing down reaches every point of a 4^3 grid of the site, within tolerance.

    The checks allow at most twice the solver's own tolerances (0.5 mm, 1 mrad).
    """
    ik = ToolIk(arm)
    down = np.array(HEADINGS["down"])
    for tool in arm.tool_names:
        q = arm.q_stow
        for p in site_grid(4):
            res = ik.solve(tool, p, down, q)
            assert res.converged, (tool, p, res.reason)
            assert np.linalg.norm(arm.tool_position(res.q, tool) - p) < POSITION_TOL_M
            assert res.axis_error_rad < AXIS_TOL_RAD
            axis = arm.tool_axis(res.q, tool)
            assert np.arctan2(np.linalg.norm(np.cross(axis, down)), axis @ down) <= 2 * AXIS_TOL_RAD
            assert np.all(res.q >= arm.q_lower) and np.all(res.q <= arm.q_upper)
            q = res.q


def test_secondary_points_horizontal_deep_in_the_hole(arm: RexArm) -> None:
    """The air knife can point along +-x and +-y at 4 ft depth across the middle of the site.

    Pointing +x the 1.5 m lance puts the wrist 1.9 m behind the target, so only the far third of
    the site (wrist in front of the slew axis) is asked for along +x.
    """
    ik = ToolIk(arm)
    for heading in ("+x", "-x", "+y", "-y"):
        for x in (0.4, 0.8, 1.2) if heading != "+x" else (1.2,):
            res = ik.solve(
                "secondary", np.array([x, 0.76, -1.22]), np.array(HEADINGS[heading]), arm.q_stow
            )
            assert res.converged, (heading, x, res.reason)
            axis = arm.tool_axis(res.q, "secondary")
            assert axis @ np.array(HEADINGS[heading]) >= np.cos(2 * AXIS_TOL_RAD)


def test_out_of_reach_is_reported_quickly(arm: RexArm) -> None:
    """A target 10 m away is out_of_reach without iterating."""
    ik = ToolIk(arm)
    res = ik.solve("primary", np.array([10.0, 0.0, -1.0]), np.array([0.0, 0.0, -1.0]), arm.q_stow)
    assert not res.converged and res.reason == "out_of_reach" and res.iterations == 0


def test_unreachable_inside_envelope_says_why(arm: RexArm) -> None:
    """A target inside the envelope but beyond the joints' reach fails with a typed reason."""
    res = ToolIk(arm, restarts=2).solve(
        "primary", np.array([3.9, 0.76, -1.5]), np.array([0.0, 0.0, -1.0]), arm.q_stow
    )
    assert not res.converged and res.reason in ("joint_limit", "singular", "out_of_reach")


def test_full_pose_ik_fixes_the_roll(arm: RexArm) -> None:
    """With a rotation given, the tcp frame's whole orientation matches it."""
    rng = np.random.default_rng(5)
    q_goal = rng.uniform(arm.q_lower * 0.6, arm.q_upper * 0.6)
    goal = arm.frame_pose_in_site(q_goal, arm.tcp_frame("primary"))
    q_seed = q_goal + rng.normal(0.0, 0.2, 7)
    res = ToolIk(arm).solve("primary", goal.translation, goal.rotation[:, 2], q_seed, goal.rotation)
    assert res.converged
    got = arm.frame_pose_in_site(res.q, arm.tcp_frame("primary"))
    # the whole rotation between the frames (roll included) and the position, as the solver
    # measures them: within its own tolerances
    angle = np.linalg.norm(pin.log3(goal.rotation @ got.rotation.T))
    assert angle < AXIS_TOL_RAD
    assert np.linalg.norm(got.translation - goal.translation) < POSITION_TOL_M


def test_ik_is_deterministic(arm: RexArm) -> None:
    """The same target and seed give bit-identical joint solutions, restarts included."""
    p, a = np.array([1.4, 0.1, -1.45]), np.array([1.0, 0.0, 0.0])
    q1 = ToolIk(arm).solve("primary", p, a, np.zeros(7)).q
    q2 = ToolIk(arm).solve("primary", p, a, np.zeros(7)).q
    assert q1.tobytes() == q2.tobytes()
    # a target that only the random restarts try (and fail): the same best attempt each time
    far, down = np.array([3.9, 0.76, -1.5]), np.array([0.0, 0.0, -1.0])
    r1, r2 = (ToolIk(arm, restarts=2).solve("primary", far, down, arm.q_stow) for _ in range(2))
    assert r1.attempts == r2.attempts == 4 and not r1.converged
    assert r1.q.tobytes() == r2.q.tobytes()


def test_an_axis_target_leaves_the_tool_roll_where_it_was(arm: RexArm) -> None:
    """Roll about the tool axis is free: the step never turns the roll joint, on oblique axes too.

    The DLS removes the axis direction from the angular rows (I - n n^T); the roll joint turns
    about n, so its column vanishes and q[roll] stays the seed's. Axes with nx * ny != 0 catch
    a projection that is not that one.
    """
    ik = ToolIk(arm, restarts=0)
    rng = np.random.default_rng(17)
    moved = 0
    for _ in range(60):
        q_seed = rng.uniform(arm.q_lower, arm.q_upper)
        q_seed[6] = rng.uniform(-1.0, 1.0)
        q_goal = q_seed + rng.normal(0.0, 0.05, 7)
        q_goal[6] = q_seed[6]
        tool = "secondary"
        p, axis = arm.tool_position(q_goal, tool), arm.tool_axis(q_goal, tool)
        res = ik.solve(tool, p, axis, q_seed)
        if not res.converged or res.iterations == 0 or res.attempts > 1:
            continue  # (the analytic seed, attempt 2, starts the roll at 0)
        moved += 1
        assert abs(res.q[6] - q_seed[6]) < 1e-9, (axis, res.q[6] - q_seed[6])
    assert moved > 30
