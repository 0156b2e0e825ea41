"""The IK's shortcuts are bit-exact: its solve is np.linalg.solve's, a tool's reach is constant."""

from __future__ import annotations

import math
from collections.abc import Callable
from fractions import Fraction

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


# The bit-for-bit tests below compare numpy code with its float form. They rest on premises
# about numpy and its BLAS, each checked here on this machine; a test runs only where its own
# premises hold, and where one does not it skips naming it. Elementwise +, -, *, / and sqrt are
# IEEE's, correctly rounded in both forms, so they need no check.
Dot = Callable[[list[float], list[float]], float]
_DOTS: dict[str, Dot] = {  # the forms the numpy code takes (the pose's rotation is column-major)
    "ndarray.dot": lambda v, w: float(np.array(v).dot(np.array(w))),
    "@": lambda v, w: float(np.array(v) @ np.array(w)),
    "a slice's .dot": lambda v, w: float(np.array([0.0, 0.0, 0.0, *v])[3:].dot(np.array(w))),
    "a 3x3's column @": lambda v, w: float(np.array([[0.0, 0.0, x] for x in v])[:, 2]
                                           @ np.array([[0.0, 0.0, x] for x in w])[:, 2]),
    "a 3x3's column .dot": lambda v, w: float(np.array([[0.0, 0.0, x] for x in v])[:, 2]
                                              .dot(np.array(w))),
}


def _premise_vectors() -> list[tuple[list[float], list[float]]]:
    """20,000 pairs of 3-vectors, the first scaled by 1e-9 to 30 (errors, axes, positions)."""
    rng = np.random.default_rng(4)
    scales = rng.choice([1e-9, 1e-3, 1.0, 30.0], size=(20_000, 1))
    return list(zip((rng.normal(size=(20_000, 3)) * scales).tolist(),
                    rng.normal(size=(20_000, 3)).tolist(), strict=True))


def _sums_left_to_right(dot: Dot) -> bool:
    """Whether `dot` of two 3-vectors, and of one with itself, is v0*w0 + v1*w1 + v2*w2 unfused."""
    for v, w in _premise_vectors():
        if (dot(v, w) != v[0] * w[0] + v[1] * w[1] + v[2] * w[2]
                or dot(v, v) != v[0] * v[0] + v[1] * v[1] + v[2] * v[2]):
            return False
    return True


def _is_libms_atan2(atan2: Callable[[float, float], float]) -> bool:
    """Whether `atan2(s, c)` on floats is math.atan2's (libm's), over the axis error's angles.

    The sine and cosine of angles across (0, pi), and of ones within 1e-12 to 0.1 of 0 and pi
    (the axis error near convergence and nearly reversed).
    """
    rng = np.random.default_rng(4)
    small = 10.0 ** rng.uniform(-12, -1, 5_000)
    angles = np.concatenate([rng.uniform(0.0, np.pi, 10_000), small, np.pi - small])
    return all(float(atan2(s, c)) == math.atan2(s, c)
               for s, c in zip(np.sin(angles).tolist(), np.cos(angles).tolist(), strict=True))


def _is_sqrt_of_dot(norm: Callable[[np.ndarray], float]) -> bool:
    """Whether `norm(v)` of a 3-vector is sqrt(v.dot(v)), as robot.ik's _norm takes it."""
    return all(float(norm(np.array(v))) == math.sqrt(np.array(v).dot(np.array(v)))
               for v, _ in _premise_vectors())


_PREMISES: dict[str, Callable[[], bool]] = {
    **{f"{name} of 3-vectors sums left to right, unfused (the BLAS's ddot)":
       (lambda dot=dot: _sums_left_to_right(dot)) for name, dot in _DOTS.items()},
    "np.arctan2 on floats is libm's atan2 (not a SIMD kernel of numpy's own)":
        lambda: _is_libms_atan2(np.arctan2),
    "np.linalg.norm of a 3-vector is sqrt(v.dot(v))":
        lambda: _is_sqrt_of_dot(lambda v: float(np.linalg.norm(v))),
}
_FAILED = [premise for premise, holds in _PREMISES.items() if not holds()]


def _needs(*words: str) -> pytest.MarkDecorator:
    """Skip unless every premise naming one of `words` holds here; the reason names the failed."""
    failed = [p for p in _FAILED if any(word in p for word in words)]
    return pytest.mark.skipif(bool(failed), reason="premise fails here, the numpy form's bytes "
                              "differ: " + "; ".join(failed))


def test_a_reordered_sum_would_be_seen() -> None:
    """The premise check can tell: a pairwise (reordered) sum differs from left to right."""
    rng = np.random.default_rng(3)
    v = rng.normal(size=(2_000, 3)).tolist()
    assert any(a * a + (b * b + c * c) != a * a + b * b + c * c for a, b, c in v)
    assert not _sums_left_to_right(lambda v, w: v[0] * w[0] + (v[1] * w[1] + v[2] * w[2]))


def _fma(a: float, b: float, c: float) -> float:
    """Return a * b + c rounded once, as a fused multiply-add gives it."""
    return float(Fraction(a) * Fraction(b) + Fraction(c))


def test_a_fused_dot_would_be_seen() -> None:
    """The dot premise fails for a dot whose products are fused into the sum (FMA kernels)."""
    assert not _sums_left_to_right(lambda v, w: _fma(v[2], w[2], _fma(v[1], w[1], v[0] * w[0])))


def test_the_dot_premise_holds_for_its_own_form() -> None:
    """A dot on floats summed left to right, the premise's own definition, passes its check."""
    assert _sums_left_to_right(lambda v, w: v[0] * w[0] + v[1] * w[1] + v[2] * w[2])


def test_another_atan2_would_be_seen() -> None:
    """The atan2 premise fails for an atan2 an ulp off libm's at times (as numpy's AVX-512 one)."""
    assert _is_libms_atan2(math.atan2)
    assert not _is_libms_atan2(lambda s, c: 2.0 * math.atan(s / (math.hypot(s, c) + c)))


def test_another_norm_would_be_seen() -> None:
    """The norm premise fails for a norm that scales before it squares (as LAPACK's dnrm2)."""
    assert _is_sqrt_of_dot(lambda v: math.sqrt(v.dot(v)))
    assert not _is_sqrt_of_dot(lambda v: (m := float(np.max(np.abs(v))))
                               * math.sqrt(float(((v / m) ** 2).sum())))


def test_a_failed_premise_is_named_in_the_skip() -> None:
    """Where a premise fails, the tests resting on it skip with its name; the others run."""
    real = _FAILED[:]
    try:
        _FAILED[:] = ["np.arctan2 on floats is libm's atan2 (not a SIMD kernel of numpy's own)"]
        mark = _needs("ddot", "arctan2")
        assert mark.args == (True,) and "np.arctan2" in mark.kwargs["reason"]
        assert _needs("ddot", "norm").args == (False,)
    finally:
        _FAILED[:] = real


@_needs("ddot", "arctan2")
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


@_needs("ddot", "norm")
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
@_needs("ddot", "arctan2", "norm")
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


def test_a_path_of_solves_each_from_the_last_answer_is_the_reference(
        arm: RexArm, monkeypatch: pytest.MonkeyPatch) -> None:
    """Solves chained along paths, each from the last answer, give the reference's bytes.

    The chain takes the last answer's Jacobian again: it computes fewer than the reference.
    """
    rng = np.random.default_rng(5)
    jacobians = {"now": 0, "ref": 0}
    counting = ["now"]
    real = pin.computeFrameJacobian

    def counted(*args: object) -> np.ndarray:
        jacobians[counting[0]] += 1
        return real(*args)

    monkeypatch.setattr(pin, "computeFrameJacobian", counted)
    now, ref = ToolIk(arm), ReferenceIk(arm)
    for path in range(12):
        tool = arm.tool_names[path % 3]
        q_true = rng.uniform(arm.q_lower, arm.q_upper)
        start = arm.frame_pose_in_site(q_true, arm.tcp_frame(tool))
        axis = start.rotation[:, 2].copy()
        step = rng.normal(0.0, 0.05, 3)
        q_now = q_ref = q_true
        for k in range(8):  # a strip of targets a few centimetres apart; the first is exact
            p = start.translation + k * step
            counting[0] = "now"
            got = now.solve(tool, p, axis, q_now)
            counting[0] = "ref"
            want = ref.solve(tool, p, axis, q_ref)
            assert _same(got, want), (path, k)
            q_now, q_ref = got.q, want.q
    assert jacobians["now"] < jacobians["ref"], jacobians
