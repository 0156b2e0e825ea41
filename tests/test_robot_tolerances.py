"""The robot's own tolerances, held tight: IK convergence, shank soil slack, motion sampling."""

from __future__ import annotations

from collections.abc import Iterator, Sequence

import numpy as np
import pytest
from robot_fixtures import DOWN, SITE, arm

from robot.clearance import Box, ClearanceChecker, ClearanceReport
from robot.ik import AXIS_TOL_RAD, POSITION_TOL_M, ToolIk
from robot.model import HEADINGS, RexArm
from robot.motion import MotionPlan, ToolTarget, plan_motion

__all__ = ["arm"]
# Tests accept at most twice the code's own tolerance.
AXIS_BOUND_RAD = 2 * AXIS_TOL_RAD
POSITION_BOUND_M = 2 * POSITION_TOL_M
SHANK_TO_TCP_M = 0.30  # the auger's shank ends where its 0.3 m cutting zone starts (urdf)


def _angle(a: np.ndarray, b: np.ndarray) -> float:
    """Angle between two directions [rad], accurate near zero (atan2 of cross and dot)."""
    return float(np.arctan2(np.linalg.norm(np.cross(a, b)), float(a @ b)))


def test_repointing_down_to_plus_y_converges_only_with_the_axis_met(arm: RexArm) -> None:
    """From a down pose at the same point, re-pointing the air knife to +y turns its axis 90 deg.

    A solve that reports `converged` has met both the position and the axis (the seed already
    meets the position, so a solver that forgot the axis would stop at once with 90 deg off).
    """
    ik = ToolIk(arm)
    p = np.array([0.8, 0.76, -1.22])
    down = ik.solve("secondary", p, np.array(DOWN), arm.q_stow)
    assert down.converged
    plus_y = np.array(HEADINGS["+y"])
    res = ik.solve("secondary", p, plus_y, down.q)
    assert res.converged, res.reason
    assert res.axis_error_rad < AXIS_TOL_RAD and res.position_error_m < POSITION_TOL_M
    assert _angle(arm.tool_axis(res.q, "secondary"), plus_y) <= AXIS_BOUND_RAD
    assert np.linalg.norm(arm.tool_position(res.q, "secondary") - p) <= POSITION_BOUND_M


def test_a_failed_solve_reports_the_errors_it_left(arm: RexArm) -> None:
    """An unconverged result carries the best errors found, at least one above its tolerance."""
    res = ToolIk(arm, restarts=1).solve(
        "primary", np.array([3.9, 0.76, -1.5]), np.array(DOWN), arm.q_stow
    )
    assert not res.converged and res.reason is not None
    assert res.position_error_m >= POSITION_TOL_M or res.axis_error_rad >= AXIS_TOL_RAD
    got = arm.tool_position(res.q, "primary")
    assert np.linalg.norm(got - [3.9, 0.76, -1.5]) == pytest.approx(res.position_error_m, abs=1e-9)


def _shank_in_soil_report(
    arm: RexArm, depth_m: float, soil_slack_m: float | None = None
) -> ClearanceReport:
    """Check the auger plumb, its shank's end `depth_m` below the floor of a wide hole."""
    tcp = np.array([0.7, 0.7, -0.45])
    res = ToolIk(arm).solve("primary", tcp, np.array(DOWN), arm.q_stow)
    assert res.converged
    shank_end_z = float(arm.tool_position(res.q, "primary")[2]) + SHANK_TO_TCP_M
    hole = Box((0.2, 0.2, shank_end_z + depth_m), (1.2, 1.2, 0.0), "hole")
    if soil_slack_m is None:
        return ClearanceChecker(arm, "primary", [], [hole], SITE).check(res.q)
    checker = ClearanceChecker(arm, "primary", [], [hole], SITE, soil_slack_m=soil_slack_m)
    return checker.check(res.q)


@pytest.mark.parametrize("depth_m", [0.010, 0.020, 0.0249])
def test_the_shank_may_graze_soil_up_to_2_5_cm(arm: RexArm, depth_m: float) -> None:
    """The auger's shank follows its cutter into loosened soil: 1 to 2.5 cm below it is allowed."""
    assert _shank_in_soil_report(arm, depth_m).ok


def test_the_shank_3_cm_into_soil_is_refused(arm: RexArm) -> None:
    """3 cm of soil over the shank's end is a soil violation on the shank, needing -2.5 cm."""
    report = _shank_in_soil_report(arm, 0.030)
    v = report.violation
    assert v is not None and v.kind == "soil" and v.pair == ("primary", "soil")
    assert v.distance_m == pytest.approx(-0.030, abs=1e-3)
    assert v.required_m == pytest.approx(-0.025)


def test_a_callers_wider_slack_applies_to_the_shank_too(arm: RexArm) -> None:
    """The shank gets the wider of its own 2.5 cm and the caller's slack: 3.5 cm needs 4 cm."""
    assert not _shank_in_soil_report(arm, 0.035).ok
    assert _shank_in_soil_report(arm, 0.035, soil_slack_m=0.04).ok


def _record_samples(monkeypatch: pytest.MonkeyPatch) -> list[np.ndarray]:
    """Record every configuration batch motion planning checks for clearance."""
    seen: list[np.ndarray] = []
    original = ClearanceChecker.check_path

    def recording(self: ClearanceChecker, qs: np.ndarray, stop_at_first: bool = True,
                  marks: Sequence[int] = ()) -> ClearanceReport:
        seen.append(np.array(qs, dtype=float).reshape(-1, self.arm.model.nq))
        return original(self, qs, stop_at_first, marks)

    monkeypatch.setattr(ClearanceChecker, "check_path", recording)
    return seen


def _tip_steps(arm: RexArm, batches: list[np.ndarray]) -> Iterator[float]:
    """How far the tool's cutting point moves between consecutive checked samples [m]."""
    for qs in batches:
        tips = np.array([arm.tool_position(q, "primary") for q in qs])
        yield from np.linalg.norm(np.diff(tips, axis=0), axis=1).tolist()


def _plan_sweep(arm: RexArm, tolerance_m: float) -> MotionPlan:
    """Sweep the auger across the site above ground (mostly slew), a pipe buried below."""
    pipe = Box((0.0, 0.9, -1.3), (1.524, 1.0, -1.2), "target", tolerance_m)
    plan = plan_motion(
        arm, "primary", arm.q_stow,
        [ToolTarget((0.3, 0.3, 0.2), DOWN), ToolTarget((0.3, 1.2, 0.2), DOWN)],
        [pipe], [], SITE,
    )
    assert isinstance(plan, MotionPlan), plan
    return plan


def test_a_2_cm_obstacle_tolerance_samples_clearance_every_2_cm(
    arm: RexArm, monkeypatch: pytest.MonkeyPatch
) -> None:
    """With a 0.02 m tolerance no checked sample is over 0.02 m of tool travel from the last."""
    coarse = _record_samples(monkeypatch)
    _plan_sweep(arm, 0.0)
    assert max(_tip_steps(arm, coarse)) > 0.02  # the default spacing is wider
    fine = _record_samples(monkeypatch)
    _plan_sweep(arm, 0.02)
    steps = list(_tip_steps(arm, fine))
    assert len(steps) > 50 and max(steps) <= 0.02


def test_the_analytic_seed_solves_a_plumb_target_outright(arm: RexArm) -> None:
    """For a tool pointing down the planar geometry is exact: within the IK's own tolerances."""
    from robot_fixtures import site_grid

    from robot.ik import analytic_seed

    down = np.array(DOWN)
    for tool in ("primary", "secondary"):
        for p in site_grid(3):
            q = analytic_seed(arm, tool, p, down)
            assert np.linalg.norm(arm.tool_position(q, tool) - p) <= POSITION_TOL_M
            assert _angle(arm.tool_axis(q, tool), down) <= AXIS_TOL_RAD
