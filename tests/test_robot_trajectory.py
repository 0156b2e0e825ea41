"""Tests for robot.trajectory: chained ruckig segments stay within every joint limit."""

from __future__ import annotations

import numpy as np
from robot_fixtures import arm

from robot.model import RexArm
from robot.motion import limits_of
from robot.trajectory import (
    JointLimits,
    JointTrajectory,
    check_limits,
    check_limits_at_rest,
    plan_segments,
)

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


def _first_breach_by_quantity(traj, limits, dt_s, slack=1e-6):  # type: ignore[no-untyped-def]
    """The reference: each quantity compared on its own, the first row, then q, v, a, joint."""
    n = max(2, int(np.ceil(traj.duration_s / dt_s)) + 1)
    times = np.linspace(0.0, traj.duration_s, n)
    states = traj.sample_states(times)
    checks = (("position", limits.q_lower, limits.q_upper),
              ("velocity", -limits.v_max, limits.v_max),
              ("acceleration", -limits.a_max, limits.a_max))
    for k in range(n):
        for value, (name, lo, hi) in zip(states, checks, strict=True):
            v = value[k]
            for j in range(len(v)):
                if v[j] < lo[j] - slack or v[j] > hi[j] + slack:
                    bound = lo[j] if v[j] < lo[j] else hi[j]
                    return j, name, float(times[k]), float(v[j]), float(bound)
    return None


def test_check_limits_reports_the_first_breach_as_each_quantity_checked_alone(arm: RexArm) -> None:
    """The fused check names the same breach as a row-by-row, quantity-by-quantity scan."""
    rng = np.random.default_rng(21)
    limits = limits_of(arm)
    found = 0
    for _ in range(40):
        wps = rng.uniform(arm.q_lower, arm.q_upper, size=(3, 7))
        traj = plan_segments(wps, limits)
        scale = rng.uniform(0.3, 1.05, size=(3, 7))
        span = arm.q_upper - arm.q_lower
        tight = JointLimits(arm.q_lower + span * (1 - scale[0]) / 2,
                            arm.q_upper - span * (1 - scale[0]) / 2,
                            limits.v_max * scale[1], limits.a_max * scale[2], limits.j_max)
        got = check_limits(traj, tight, dt_s=0.05)
        want = _first_breach_by_quantity(traj, tight, 0.05)
        if want is None:
            assert got is None
            continue
        found += 1
        assert got is not None
        assert (got.joint, got.quantity, got.t_s, got.value, got.bound) == want
    assert found > 20  # the draw does tighten limits below the plans


def _chain(rng: np.random.Generator, arm: RexArm) -> np.ndarray:
    """Waypoints within the limits: random, at a limit, or a hair's move from the last one."""
    wps = [rng.uniform(arm.q_lower, arm.q_upper)]
    for _ in range(4):
        q = rng.uniform(arm.q_lower, arm.q_upper)
        kind = rng.integers(0, 4, size=7)
        q = np.where(kind == 1, arm.q_lower, np.where(kind == 2, arm.q_upper, q))
        near = np.clip(wps[-1] + rng.normal(0.0, 1e-4, 7), arm.q_lower, arm.q_upper)
        wps.append(np.where(kind == 3, near, q))
    return np.array(wps)


def test_rest_to_rest_chains_between_in_limit_waypoints_never_breach_a_limit(arm: RexArm) -> None:
    """The bound behind the waypoint check: sampled every 5 ms, no rest-to-rest chain breaches.

    Waypoints at the limits, in between, and 1e-4 apart: whenever `check_limits_at_rest`
    clears a chain without sampling it, dense sampling finds no breach either.
    """
    rng = np.random.default_rng(27)
    limits = limits_of(arm)
    for _ in range(60):
        traj = plan_segments(_chain(rng, arm), limits)
        assert check_limits_at_rest(traj, limits) is None
        assert check_limits(traj, limits, dt_s=0.005) is None


def test_a_waypoint_out_of_limits_is_decided_by_sampling(arm: RexArm) -> None:
    """With a waypoint beyond a position limit, the answer is the sampled check's own."""
    limits = limits_of(arm)
    wps = np.array([arm.q_stow, arm.q_stow, arm.q_stow], dtype=float)
    wps[1, 3] = arm.q_upper[3] + 0.05  # the telescope past its travel
    traj = plan_segments(wps, limits)
    got, want = check_limits_at_rest(traj, limits, 0.1), check_limits(traj, limits, 0.1)
    assert got is not None and got == want and got.quantity == "position" and got.joint == 3


def test_sampled_positions_are_the_states_positions_bit_for_bit(arm: RexArm) -> None:
    """`sample_positions` gives `sample_states`' positions, the times clamped alike."""
    rng = np.random.default_rng(28)
    for _ in range(30):
        traj = plan_segments(rng.uniform(arm.q_lower, arm.q_upper, size=(4, 7)), limits_of(arm))
        times = np.concatenate([np.linspace(0.0, traj.duration_s, 23), [-1.0, 1e9]])
        assert traj.sample_positions(times) == traj.sample_states(times)[0].tolist()


def test_only_a_rest_to_rest_trajectory_with_its_own_limits_skips_sampling() -> None:
    """Limits tighter than the timing's, or a trajectory not from plan_segments: sampled."""
    loose = JointLimits(np.full(1, -9.0), np.full(1, 9.0), np.ones(1), np.ones(1), np.ones(1))
    traj = plan_segments(np.array([[0.0], [5.0]]), loose)
    tight = JointLimits(loose.q_lower, loose.q_upper, np.full(1, 0.5), np.ones(1), np.ones(1))
    assert check_limits_at_rest(traj, tight) == check_limits(traj, tight) is not None
    copied = JointTrajectory(traj.waypoints, traj.segments)  # same segments, no timing known
    slow = JointLimits(loose.q_lower, loose.q_upper, loose.v_max, np.full(1, 0.1), np.ones(1))
    assert check_limits_at_rest(copied, slow) == check_limits(copied, slow) is not None
    assert check_limits_at_rest(traj, loose) is None


def test_limits_that_timed_a_plan_still_copy_and_pickle() -> None:
    """The ruckig solver kept on a JointLimits record is left out of its copies and pickles."""
    import copy
    import pickle

    limits = JointLimits(np.full(2, -3.0), np.full(2, 3.0), np.ones(2), np.ones(2), np.full(2, 4.0))
    first = plan_segments(np.array([[0.0, 0.0], [0.5, -0.2]]), limits)
    for twin in (copy.deepcopy(limits), pickle.loads(pickle.dumps(limits))):
        assert "_rest_to_rest" not in twin.__dict__
        np.testing.assert_array_equal(twin.v_max, limits.v_max)
        again = plan_segments(np.array([[0.0, 0.0], [0.5, -0.2]]), twin)
        assert again.duration_s == first.duration_s
