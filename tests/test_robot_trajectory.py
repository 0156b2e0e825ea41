"""Tests for robot.trajectory: chained ruckig segments stay within every joint limit."""

from __future__ import annotations

import numpy as np
from robot_fixtures import arm

from robot.model import RexArm
from robot.motion import limits_of
from robot.trajectory import JointLimits, check_limits, plan_segments

__all__ = ["arm"]


def test_sampled_trajectories_never_exceed_a_joint_limit(arm: RexArm) -> None:
    """Random waypoint chains sampled every 10 ms stay within position, speed and accel limits."""
    rng = np.random.default_rng(11)
    limits = limits_of(arm)
    for _ in range(5):
        wps = rng.uniform(arm.q_lower, arm.q_upper, size=(4, 7))
        traj = plan_segments(wps, limits)
        assert check_limits(traj, limits, dt_s=0.01) is None
        np.testing.assert_allclose(traj.sample(traj.duration_s), wps[-1], atol=1e-9)
        np.testing.assert_allclose([traj.sample(t) for t in traj.times], wps, atol=1e-9)


def test_segments_are_straight_in_joint_space(arm: RexArm) -> None:
    """Phase-synchronised rest-to-rest segments follow the straight line between waypoints."""
    rng = np.random.default_rng(12)
    wps = rng.uniform(arm.q_lower, arm.q_upper, size=(3, 7))
    traj = plan_segments(wps, limits_of(arm))
    for k in range(2):
        d = wps[k + 1] - wps[k]
        for t in np.linspace(traj.times[k], traj.times[k + 1], 50):
            off = traj.sample(float(t)) - wps[k]
            assert np.linalg.norm(off - (off @ d) / (d @ d) * d) < 1e-9


def test_check_limits_finds_a_breach() -> None:
    """A limit tightened below the planned speed is reported with its joint and quantity."""
    loose = JointLimits(np.full(1, -9.0), np.full(1, 9.0), np.ones(1), np.ones(1), np.ones(1))
    traj = plan_segments(np.array([[0.0], [5.0]]), loose)
    tight = JointLimits(loose.q_lower, loose.q_upper, np.full(1, 0.5), np.ones(1), np.ones(1))
    breach = check_limits(traj, tight)
    assert breach is not None and breach.quantity == "velocity" and breach.joint == 0
