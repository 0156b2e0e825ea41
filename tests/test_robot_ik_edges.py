"""IK edges: a reversed axis, the analytic seed off plumb, the best failed try, a met seed."""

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


def test_a_met_target_returns_its_seed_unmoved(arm: RexArm) -> None:
    """Seeded with a configuration that meets the target, the solver returns it, bit for bit.

    There is no posture step after the target is met (the one there was never moved: see
    robot/ik.py), so nothing spends the arm's redundancy.
    """
    target = np.array([0.3, 0.4, -0.8])
    first = ToolIk(arm).solve("primary", target, DOWN, arm.q_stow)
    assert first.converged and first.iterations > 0
    again = ToolIk(arm).solve("primary", target, DOWN, first.q)
    assert again.converged and again.iterations == 0
    assert again.q.tobytes() == first.q.tobytes()
