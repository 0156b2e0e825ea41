"""A blended plan that overshoots a joint's position limit stops at its vias instead of failing.

Ruckig Community ignores position limits, and the blend checks a moving segment only at its own
samples: a joint braking onto a via at its limit may pass it between them, which the plan's
sampled limit check then finds. The case below is one such pass, recorded from a keyhole run
(`rex new-world --seed 5023 --ground realistic --obstructions 4`, sequence, seed 5000): the air
knife along a trench floor with the telescope drawn fully in at several vias. It was recorded
with the blend's former five via scales and its former sampling of a moving segment (split by
the interval's whole path, not its peak speed), which these tests keep (`RECORDED_SCALES`,
`_recorded_samples`): with today's the blend finds the overshoot at its own samples or brakes
onto those vias inside the limit, and the fallback is not needed there.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import robot.blend as blend
import robot.blend_search as blend_search
from robot.blend import plan_checked_blend
from robot.clearance import Box, ClearanceChecker
from robot.leg_sampling import reach_radii
from robot.model import RexArm, TruckPlacement
from robot.motion import MotionFailure, MotionPlan, ToolTarget, limits_of, plan_motion
from robot.trajectory import JointTrajectory, check_limits

Q0 = (
    -0.059323007890578885,
    0.5204512768425449,
    1.9450236543662012,
    0.0007838471265390428,
    0.14622298269163672,
    -5.773144910268828e-08,
    -3.1541272407177886e-16,
)  # slew, boom, stick, telescope, wrist pitch, wrist yaw, roll [rad, m]
TARGETS = tuple(  # along the floor, the lance plumb (5 deg of tilt and a little slide allowed)
    ToolTarget(p, (0.0, 0.0, -1.0), 0.08726646259971647, (0.0, 0.003727216086081807, 0.0))
    for p in (
        (0.0508, 0.6210491519911546, -0.7465862686925642),
        (0.1524, 0.6210491519911546, -0.7465862686925642),
        (0.254, 0.6210491519911546, -0.7465862686925642),
        (0.3556, 0.6210491519911546, -0.7465862686925642),
        (0.45720000000000005, 0.6210491519911546, -0.7465862686925642),
        (0.5588, 0.6210491519911546, -0.7465862686925642),
        (0.6604, 0.6210491519911546, -0.7465862686925642),
        (0.762, 0.6210491519911546, -0.7465862686925642),
        (0.8636, 0.6210491519911546, -0.7465862686925642),
        (0.9652000000000001, 0.6210491519911546, -0.7465862686925642),
        (1.0668, 0.6210491519911546, -0.7465862686925642),
        (1.1684, 0.6210491519911546, -0.7465862686925642),
        (1.27, 0.6210491519911546, -0.7465862686925642),
        (1.3716000000000002, 0.6210491519911546, -0.7465862686925642),
        (1.4732, 0.6210491519911546, -0.7465862686925642),
    )
)
FREE = (  # what was excavated, and the pass's own swept box
    Box((0.0, 0.6569290432854311, -0.5233221891572648),
        (1.524, 0.758529043285431, 0.0)),
    Box((0.0, 0.35959471981899105, -0.15026726743286595),
        (1.524, 0.664394719818991, 0.0)),
    Box((0.0, 0.35959471981899105, -0.5233221891572648),
        (1.524, 0.664394719818991, -0.15026726743286595)),
    Box((0.0, 0.664394719818991, -0.5374149575314795),
        (1.524, 0.8377545024075439, 0.0)),
    Box((0.0, 0.664394719818991, -0.9698503482278635),
        (1.524, 0.8377545024075439, -0.5374149575314795)),
    Box((0.0, 0.5777035841633182, -0.9698503482278635),
        (1.524, 0.664394719818991, -0.5233221891572648)),
    Box((0.0, 0.5777035841633182, -0.7465862686925642),
        (1.524, 0.664394719818991, -0.6907702488087393)),
)
SITE = Box((0.0, 0.0, -1.524), (1.524, 1.524, 0.0), "site")
RECORDED_SCALES = (3.0, 2.0, 1.5, 1.0, 0.5)  # the via scales the case was recorded with


def _recorded_samples(seg: object, radii: np.ndarray, a_max: np.ndarray,
                      step_m: float) -> np.ndarray:
    """`segment_samples` as the case was recorded: each interval split by its whole path."""
    duration = float(seg.duration)  # type: ignore[attr-defined]
    n = max(2, math.ceil(duration / blend.COARSE_DT_S) + 1)
    edges = np.linspace(0.0, duration, n)
    states = [seg.at_time(t) for t in edges]  # type: ignore[attr-defined]
    speed = np.abs(np.array([state[1] for state in states], dtype=float))
    dt = duration / (n - 1)
    moved = dt * (0.5 * (speed[:-1] + speed[1:]) + 0.25 * a_max * dt)
    out: list[list[float]] = []
    for i, x in enumerate((moved @ radii / step_m).tolist()):
        for t in np.linspace(edges[i], edges[i + 1], max(1, math.ceil(x)) + 1)[1:-1]:
            out.append(list(seg.at_time(t)[0]))  # type: ignore[attr-defined]
        out.append(list(states[i + 1][0]))
    return np.array(out, dtype=float)


@pytest.fixture(autouse=True)
def _recorded_blend(monkeypatch: pytest.MonkeyPatch) -> None:
    """Blend with the via scales and sampling the case was recorded with.

    The premise needs its overshoot between the blend's own samples.
    """
    monkeypatch.setattr(blend_search, "VIA_SCALES", RECORDED_SCALES)
    monkeypatch.setattr(blend, "segment_samples", _recorded_samples)


def _truck() -> RexArm:
    return RexArm.load(TruckPlacement(-0.9, 0.762, 0.0))  # the world's truck


def _plan(blend: bool) -> MotionPlan | MotionFailure:
    return plan_motion(_truck(), "secondary", np.array(Q0), TARGETS, [], FREE, SITE, blend=blend)


def test_the_blend_alone_would_break_the_telescope_limit() -> None:
    """The premise: blending every via it can, this pass's telescope passes below 0 m."""
    stopped = _plan(blend=False)
    assert isinstance(stopped, MotionPlan)
    truck, waypoints = _truck(), stopped.trajectory.waypoints
    radii = np.array([reach_radii(truck, "secondary", list(waypoints[k:k + 2]))
                      for k in range(len(waypoints) - 1)])
    checker = ClearanceChecker(truck, "secondary", [], FREE, SITE)
    blended, _ = plan_checked_blend(waypoints, limits_of(truck), checker, radii, 0.05)
    assert blended.vias_blended > 0
    breach = check_limits(blended.trajectory, limits_of(truck), dt_s=0.1)
    assert breach is not None and breach.quantity == "position"
    assert truck.joint_names[breach.joint] == "telescope_extend"


def test_an_overshooting_blend_falls_back_to_stopping_at_every_via() -> None:
    """The plan is the rest-to-rest one through the same waypoints, within every limit."""
    blended, stopped = _plan(blend=True), _plan(blend=False)
    assert isinstance(blended, MotionPlan) and isinstance(stopped, MotionPlan)
    assert blended.vias == len(stopped.trajectory.waypoints) - 2 > 0
    assert blended.vias_blended == 0
    np.testing.assert_array_equal(blended.trajectory.waypoints, stopped.trajectory.waypoints)
    assert blended.duration_s == stopped.duration_s
    assert blended.min_clearance_m == stopped.min_clearance_m
    assert check_limits(blended.trajectory, limits_of(_truck()), dt_s=0.02) is None


def test_rest_to_rest_plans_are_not_sampled_for_their_limits(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """Stopping at every via, a plan's limits are its waypoints' (no trajectory sampling).

    Blended, the trajectory is sampled once; its rest-to-rest fallback is not sampled again.
    """
    calls: list[int] = []
    sample = JointTrajectory.sample_states_stacked

    def counted(self: JointTrajectory, times_s: np.ndarray) -> np.ndarray:
        calls.append(len(times_s))
        return sample(self, times_s)

    monkeypatch.setattr(JointTrajectory, "sample_states_stacked", counted)
    assert isinstance(_plan(blend=False), MotionPlan)
    assert calls == []
    fallback = _plan(blend=True)
    assert isinstance(fallback, MotionPlan) and fallback.vias_blended == 0
    assert len(calls) == 1
