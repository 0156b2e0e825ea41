"""IK edges: an exactly reversed axis, the analytic seed off plumb, the best failed try, posture."""

from __future__ import annotations

import numpy as np
import pytest
from robot_fixtures import arm

from robot.ik import AXIS_TOL_RAD, POSITION_TOL_M, ToolIk, analytic_seed
from robot.model import HEADINGS, RexArm

__all__ = ["arm"]
DOWN = np.array([0.0, 0.0, -1.0])


def _angle(a: np.ndarray, b: np.ndarray) -> float:
    """Angle between two directions [rad], accurate near zero."""
    return float(np.arctan2(np.linalg.norm(np.cross(a, b)), float(a @ b)))


def test_reversing_an_exactly_horizontal_axis_converges(arm: RexArm) -> None:
    """From a pose whose air knife points exactly +x, pointing it -x still converges."""
    q_plus_x = np.array([0.0, 0.8, 1.6, 0.3, 0.8 - 1.6, 0.0, 0.0])  # the wrist cancels the arm
    axis = arm.tool_axis(q_plus_x, "secondary")
    assert np.linalg.norm(np.cross(axis, [1.0, 0.0, 0.0])) < 1e-12  # exactly opposite the goal
    p = np.array([0.8, 0.76, -1.22])
    res = ToolIk(arm).solve("secondary", p, -axis, q_plus_x)
    assert res.converged, res.reason
    assert _angle(arm.tool_axis(res.q, "secondary"), -axis) < AXIS_TOL_RAD
    assert np.linalg.norm(arm.tool_position(res.q, "secondary") - p) < POSITION_TOL_M


@pytest.mark.parametrize(("heading", "x"), [("+x", 1.2), ("-x", 0.4), ("-x", 1.2), ("+y", 0.4),
                                            ("+y", 1.2), ("-y", 0.8)])
def test_the_analytic_seed_points_the_air_knife_along_a_horizontal_heading(
    arm: RexArm, heading: str, x: float
) -> None:
    """Off plumb the seed's wrist still makes the asked axis exactly (within the IK tolerance)."""
    goal = np.array(HEADINGS[heading])
    q = analytic_seed(arm, "secondary", np.array([x, 0.76, -1.22]), goal)
    assert _angle(arm.tool_axis(q, "secondary"), goal) < AXIS_TOL_RAD


def test_a_failed_solve_reports_its_best_attempt(arm: RexArm) -> None:
    """More restarts never report a worse miss (position error plus half the axis error [rad])."""
    far = np.array([3.9, 0.76, -1.5])
    misses = []
    for restarts in (0, 2, 8):
        res = ToolIk(arm, restarts=restarts).solve("primary", far, DOWN, arm.q_stow)
        assert not res.converged
        misses.append(res.position_error_m + 0.5 * res.axis_error_rad)
    assert misses == sorted(misses, reverse=True) and misses[-1] < misses[0]


@pytest.mark.xfail(strict=True, reason="the posture step is always zero: ToolIk._posture_step "
                   "reads getFrameJacobian after computeFrameJacobian, which fills only the tcp "
                   "frame's columns, so the telescope's Jacobian is read as zeros")
def test_posture_turns_the_telescope_steeper_somewhere_on_the_site(arm: RexArm) -> None:
    """Somewhere deep in the site, the posture iterations leave the telescope steeper than none."""
    from robot_fixtures import site_grid

    fid = arm.frame_id("telescope")
    steeper = 0
    for p in site_grid(3):
        plain = ToolIk(arm, posture_iterations=0).solve("primary", p, DOWN, arm.q_stow)
        posed = ToolIk(arm).solve("primary", p, DOWN, arm.q_stow)
        assert plain.converged and posed.converged
        dz = [arm.frame_pose_in_site(r.q, fid).rotation[2, 0] for r in (plain, posed)]
        steeper += dz[1] < dz[0] - 1e-6
    assert steeper > 0
