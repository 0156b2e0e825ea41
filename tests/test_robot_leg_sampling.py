"""Leg sampling's fast parts give numpy's answers bit for bit, and the spacing bound holds."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
from hypothesis import given, settings
from hypothesis import strategies as st
from robot_fixtures import arm

from robot.leg_sampling import GEOMETRY_MARGIN_M, leg_samples, reach_radii
from robot.model import RexArm
from robot.spacing import even_steps

__all__ = ["arm"]


@given(st.integers(min_value=0, max_value=20_000))
def test_unit_steps_are_linspace_bit_for_bit(num: int) -> None:
    """even_steps(0, 1, n), a leg's fractions, is np.linspace(0, 1, n): dtype, shape, bytes."""
    want = np.linspace(0.0, 1.0, num)
    got = even_steps(0.0, 1.0, num)
    assert got.dtype == want.dtype and got.shape == want.shape
    assert got.tobytes() == want.tobytes()


@settings(max_examples=30, deadline=None)
@given(st.lists(st.floats(-1.0, 1.0), min_size=14, max_size=14))
def test_radii_are_the_elementwise_max_of_each_ends(arm: RexArm, u: list[float]) -> None:
    """A leg's radii are, per revolute joint, the larger of its two ends' radii (1 if prismatic)."""
    span = arm.q_upper - arm.q_lower
    q_a = arm.q_lower + span * (0.5 + 0.45 * np.array(u[:7]))
    q_b = arm.q_lower + span * (0.5 + 0.45 * np.array(u[7:]))
    both = reach_radii(arm, "primary", (q_a, q_b))
    each = [reach_radii(arm, "primary", (q,)) for q in (q_a, q_b)]
    assert np.array_equal(both, np.maximum(*each))
    assert np.all(both[~arm.revolute] == 1.0)


def test_no_arm_point_moves_more_than_a_step_between_samples(arm: RexArm) -> None:
    """Between consecutive samples the tool point moves at most the step (the bound is real)."""
    q_a, q_b = arm.q_stow.copy(), arm.q_stow.copy()
    q_b[:4] += [0.8, -0.4, 0.3, 0.5]
    q_b = np.clip(q_b, arm.q_lower, arm.q_upper)
    qs = leg_samples(arm, "primary", q_a, q_b, 0.05)
    tips = np.array([arm.tool_position(q, "primary") for q in qs])
    assert len(qs) > 2
    assert float(np.max(np.linalg.norm(np.diff(tips, axis=0), axis=1))) <= 0.05


def test_leg_samples_are_their_definition_bit_for_bit(arm: RexArm) -> None:
    """Samples (cached radii and fractions or not) are q_a + linspace(0, 1, n + 1) (q_b - q_a).

    n is the ceil of the bound |q_b - q_a| . radii over the step, the radii measured afresh
    from pinocchio's placements at both ends; asked again (from the caches), the same bytes.
    """
    rng = np.random.default_rng(21)
    tcp = arm.tcp_frame("primary")
    for _ in range(25):
        q_a, q_b = (rng.uniform(arm.q_lower, arm.q_upper) for _ in range(2))
        ends = []
        for q in (q_a, q_b):
            pin.forwardKinematics(arm.model, arm.data, q)
            tip = pin.updateFramePlacement(arm.model, arm.data, tcp).translation
            r = np.ones(arm.model.nq)
            for j in np.flatnonzero(arm.revolute):
                v = tip - arm.data.oMi[int(j) + 1].translation
                r[j] = math.sqrt(v.dot(v)) + GEOMETRY_MARGIN_M
            ends.append(r)
        step = float(rng.uniform(0.01, 0.2))
        n = max(1, int(np.ceil(float(np.abs(q_b - q_a) @ np.maximum(*ends)) / step)))
        want = q_a + np.linspace(0.0, 1.0, n + 1)[:, None] * (q_b - q_a)
        for _ in range(2):
            got = leg_samples(arm, "primary", q_a, q_b, step)
            assert got.shape == want.shape and got.tobytes() == want.tobytes()
    assert not reach_radii(arm, "primary", (q_a,)).flags.writeable  # the cache is shared
