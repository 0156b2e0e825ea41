"""Tests for rex_bt.machine.timed_motion: a recorded motion is round()'s floats, short or long."""

from __future__ import annotations

import numpy as np
import pytest
from robot_fixtures import arm

from rex_bt.machine import timed_motion
from robot.model import RexArm
from robot.motion import limits_of
from robot.spacing import even_steps
from robot.trajectory import plan_segments

__all__ = ["arm"]


@pytest.mark.parametrize("legs", [1, 2, 6])
def test_samples_are_what_round_gives_each_value(arm: RexArm, legs: int) -> None:
    """Short (two samples) and long motions record the floats round(v, 5) and round(t, 4) give."""
    rng = np.random.default_rng(legs)
    stow = np.array(arm.q_stow, dtype=float)
    for _ in range(5):
        wps = np.vstack([stow + rng.uniform(-0.3, 0.3, stow.size) * (k > 0)
                         for k in range(legs + 1)])
        traj = plan_segments(wps, limits_of(arm))
        motion = timed_motion("primary", traj)
        n = max(2, int(traj.duration_s * 2.0) + 1)
        times = even_steps(0.0, traj.duration_s, n)
        assert motion.times_s == tuple(round(t, 4) for t in times.tolist())
        assert motion.q == tuple(tuple(round(v, 5) for v in q)
                                 for q in traj.sample_positions(times))
        assert all(type(v) is float for q in motion.q for v in q)
