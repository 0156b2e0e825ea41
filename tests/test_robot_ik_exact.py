"""The IK's shortcuts are bit-exact: its solve is np.linalg.solve's, a tool's reach is constant."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from ik_reference import ReferenceIk
from ik_reference import _axis_error as numpy_axis_error
from robot_fixtures import arm

from robot.ik import ToolIk, _axis_error, _clip, _solve
from robot.model import RexArm, TruckPlacement

__all__ = ["arm"]


def test_solve_is_numpy_solve_bit_for_bit() -> None:
    """On damped normal matrices like the DLS step's, both give the same bytes."""
    rng = np.random.default_rng(3)
    for n in (3, 6):
        for _ in range(50):
            jac = rng.normal(size=(n, 7))
            a, b = jac @ jac.T + 1e-3 * np.eye(n), rng.normal(size=n)
            assert _solve(a, b).tobytes() == np.linalg.solve(a, b).tobytes()


def test_tool_reach_is_the_same_every_call() -> None:
    """The memoised reach from the wrist equals a fresh arm's first answer, per tool."""
    placement = TruckPlacement(-2.5, 1.5, 0.0)
    warm = RexArm.load(placement)
    for tool in warm.tool_names:
        first = warm.tool_reach_from_wrist_m(tool)
        assert warm.tool_reach_from_wrist_m(tool) == first
        assert RexArm.load(placement).tool_reach_from_wrist_m(tool) == first > 0.0


def _numpy_dots_sum_left_to_right() -> bool:
    """The float IK's premise: numpy's dot of two 3-vectors sums left to right, unfused.

    Contiguous or a column of a 3x3 (as the session-start solver read a tcp's axis), by
    ndarray.dot or by @. It is the BLAS's property, not ours: where it does not hold, the float
    IK is still the same on every machine, but not the numpy form's bytes there.
    """
    rng = np.random.default_rng(4)
    scales = rng.choice([1e-9, 1e-3, 1.0, 30.0], size=(20_000, 1))
    for v, w in zip((rng.normal(size=(20_000, 3)) * scales).tolist(),
                    rng.normal(size=(20_000, 3)).tolist(), strict=True):
        floats = v[0] * w[0] + v[1] * w[1] + v[2] * w[2]
        column = np.array([[0.0, 0.0, v[0]], [0.0, 0.0, v[1]], [0.0, 0.0, v[2]]])[:, 2]
        if (np.array(v).dot(np.array(w)) != floats or float(column @ np.array(w)) != floats
                or column.dot(column) != v[0] * v[0] + v[1] * v[1] + v[2] * v[2]):
            return False
    return True


_PREMISE = _numpy_dots_sum_left_to_right()
needs_left_to_right_dots = pytest.mark.skipif(
    not _PREMISE, reason="this BLAS fuses or reorders 3-term dots: the numpy form's bytes differ"
)


def test_a_reordered_sum_would_be_seen() -> None:
    """The premise check can tell: a pairwise (reordered) sum differs from left to right."""
    rng = np.random.default_rng(3)
    v = rng.normal(size=(2_000, 3)).tolist()
    assert any(a * a + (b * b + c * c) != a * a + b * b + c * c for a, b, c in v)


@needs_left_to_right_dots
def test_axis_error_on_floats_is_the_numpy_form() -> None:
    """Over random, near-parallel, parallel and opposite axes: the same three floats."""
    rng = np.random.default_rng(5)
    for k in range(20_000):
        now = rng.normal(size=3)
        now /= np.linalg.norm(now)
        if k % 4 == 0:  # a near miss, as at convergence
            goal = now + rng.normal(size=3) * 10.0 ** rng.uniform(-14, -2)
        elif k % 4 == 1:
            goal = rng.normal(size=3)
        else:  # exactly along or against (the s < 1e-12 branches), or nearly against
            goal = now * (1.0 if k % 8 == 2 else -1.0) + (k % 16 == 3) * rng.normal(size=3) * 1e-9
        goal /= np.linalg.norm(goal)
        want = numpy_axis_error(now, goal)
        assert np.array(_axis_error(*now.tolist(), *goal.tolist())).tobytes() == want.tobytes()


def test_the_homogeneous_pose_holds_rotation_and_translation_as_they_are(arm: RexArm) -> None:
    """The float IK reads a tcp's axis and position off `homogeneous`: the same bytes."""
    rng = np.random.default_rng(6)
    for tool in arm.tool_names:
        fid = arm.tcp_frame(tool)
        for _ in range(200):
            pin.computeFrameJacobian(arm.model, arm.data, rng.uniform(arm.q_lower, arm.q_upper),
                                     fid, pin.LOCAL_WORLD_ALIGNED)
            pose = pin.updateFramePlacement(arm.model, arm.data, fid)
            h = pose.homogeneous
            assert h[:3, 3].tobytes() == pose.translation.tobytes()
            assert h[:3, 2].tobytes() == pose.rotation[:, 2].tobytes()


def test_clip_is_numpy_clip(arm: RexArm) -> None:
    """At, inside and beyond the limits, signed zeros too: np.clip's bytes."""
    rng = np.random.default_rng(8)
    lo, hi = arm.q_lower, arm.q_upper
    for _ in range(2_000):
        q = rng.uniform(lo - 0.5, hi + 0.5)
        pick = rng.integers(4, size=7)
        q = np.where(pick == 0, lo, np.where(pick == 1, hi, q))
        q[rng.random(7) < 0.1] = -0.0
        assert _clip(q, lo, hi).tobytes() == np.clip(q, lo, hi).tobytes()


@needs_left_to_right_dots
def test_the_envelope_test_is_the_numpy_form_at_its_boundary(arm: RexArm) -> None:
    """Targets whose wrist is within a few ulps of the envelope's sphere: the same verdicts."""
    rng = np.random.default_rng(9)
    env = arm.envelope
    verdicts = set()
    for k in range(6_000):
        tool = arm.tool_names[k % 3]
        u, axis = rng.normal(size=3), rng.normal(size=3)
        u, axis = u / np.linalg.norm(u), axis / np.linalg.norm(axis)
        radius = env.max_radius_m * (1.0 + (k % 7 - 3) * np.finfo(float).eps)
        position = env.slew_centre_in_site + radius * u + arm.tool_reach_from_wrist_m(tool) * axis
        wrist = position - arm.tool_reach_from_wrist_m(tool) * axis
        want = bool(np.linalg.norm(wrist - env.slew_centre_in_site) <= env.max_radius_m)
        assert arm.within_envelope(position, axis, tool) is want
        verdicts.add(want)
    assert verdicts == {True, False}


def _cases(arm: RexArm, n: int, seed: int) -> list[tuple[str, np.ndarray, np.ndarray, np.ndarray,
                                                         np.ndarray | None]]:
    """Make `n` IK problems (tool, position, axis, seed q, rotation or None) like a run's.

    Targets are a random configuration's tool pose, some moved off it (some out of reach) or
    with an axis not of unit length; seeds are near the answer (a pass's warm start), anywhere,
    or with joints at, or beyond, their limits (the pinned-joint and clipping paths); one in
    eight fixes the full orientation.
    """
    rng = np.random.default_rng(seed)
    lo, hi = arm.q_lower, arm.q_upper
    out = []
    for k in range(n):
        tool = arm.tool_names[k % 3]
        q_true = rng.uniform(lo, hi)
        pose = arm.frame_pose_in_site(q_true, arm.tcp_frame(tool))
        position, rotation = pose.translation.copy(), pose.rotation.copy()
        kind = rng.integers(4)
        if kind == 0:  # near the answer
            q_seed = q_true + rng.normal(0.0, 0.05, 7)
        elif kind == 1:  # anywhere
            q_seed = rng.uniform(lo, hi)
        elif kind == 2:  # some joints at a limit, some beyond
            q_seed = rng.uniform(lo, hi)
            at = rng.random(7) < 0.4
            q_seed[at] = np.where(rng.random(7) < 0.5, lo, hi)[at]
            q_seed[at & (rng.random(7) < 0.3)] += rng.normal(0.0, 0.1)
        else:  # the target moved: further, perhaps out of reach
            q_seed = q_true + rng.normal(0.0, 0.2, 7)
            position = position + rng.normal(0.0, 0.4, 3)
        axis = rotation[:, 2] * (rng.uniform(0.5, 2.0) if rng.random() < 0.2 else 1.0)
        out.append((tool, position, axis, q_seed, rotation if k % 8 == 7 else None))
    return out


def _same(a: object, b: object) -> bool:
    """Two IkResults alike to the byte: q, errors, and the counts and flags."""
    fields = ("converged", "reason", "iterations", "attempts")
    return (a.q.tobytes() == b.q.tobytes()  # type: ignore[attr-defined]
            and np.float64(a.position_error_m).tobytes()  # type: ignore[attr-defined]
            == np.float64(b.position_error_m).tobytes()  # type: ignore[attr-defined]
            and np.float64(a.axis_error_rad).tobytes()  # type: ignore[attr-defined]
            == np.float64(b.axis_error_rad).tobytes()  # type: ignore[attr-defined]
            and all(getattr(a, f) == getattr(b, f) for f in fields))


@pytest.mark.slow
@needs_left_to_right_dots
def test_the_solver_is_the_reference_bit_for_bit(arm: RexArm) -> None:
    """Each of 3,000 random answers is the session-start solver's, q and all, byte for byte.

    Three settings: a run's, `rex reach`'s, and few restarts from another RNG seed.
    """
    settings = ((60, 8, 0), (40, 1, 0), (60, 2, 7))
    kinds = {"converged": 0, "failed": 0, "pinned": 0}
    for i, (iterations, restarts, seed) in enumerate(settings):
        now, ref = ToolIk(arm, iterations, restarts, seed), ReferenceIk(arm, iterations, restarts,
                                                                         seed)
        for case in _cases(arm, 1000, seed=11 + i):
            got, want = now.solve(*case), ref.solve(*case)
            assert _same(got, want), case
            kinds["converged" if want.converged else "failed"] += 1
            kinds["pinned"] += bool(np.any((want.q == arm.q_lower) | (want.q == arm.q_upper)))
    # each path is exercised, not only the easy one
    assert kinds["failed"] > 50 and kinds["pinned"] > 100 and kinds["converged"] > 2000, kinds
