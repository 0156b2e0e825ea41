"""Tests for robot.blend: passes through waypoints moving, within every limit and clearance rule."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from robot_fixtures import DOWN, SITE, arm

from rex_bt.errors import RulebookError
from rex_bt.knowledge.rulebook import load_rulebook, parse_rulebook, shipped_names
from rex_bt.run.config import RunConfig
from rex_bt.run.runner import PAPER_EXAMPLE, run_scenario
from rex_bt.world.scenario import load_scenario
from robot.blend import (
    MAX_DEVIATION_M,
    Blended,
    deviation_m,
    plan_blended,
    plan_checked_blend,
    segment_samples,
    via_velocities,
)
from robot.clearance import Box, ClearanceChecker, ClearanceReport
from robot.leg_sampling import reach_radii
from robot.model import RexArm
from robot.motion import MotionPlan, ToolTarget, limits_of, plan_motion
from robot.trajectory import JointLimits, JointTrajectory, plan_segments

__all__ = ["arm"]
HOLE = Box((0.0, 0.0, -0.6), (1.524, 1.524, 0.0), "hole")
# an L-shaped pass in the hole: along +y at x = 0.3, then along +x at y = 1.3
L_PASS = [(0.3, 0.8, -0.3), (0.3, 1.3, -0.3), (0.8, 1.3, -0.3), (1.3, 1.3, -0.3)]
POLE = ((-0.3, 1.1, -0.5), (0.0, 1.5, -0.1))  # beside the pass, outside its first corner
POLE_TOLERANCE_M = 0.14


def _chains(arm: RexArm, n: int, seed: int) -> list[np.ndarray]:
    """Waypoint chains that mostly keep their direction (some joints reverse), inside limits."""
    rng = np.random.default_rng(seed)
    span = arm.q_upper - arm.q_lower
    chains = []
    for _ in range(n):
        start = rng.uniform(arm.q_lower + 0.3 * span, arm.q_upper - 0.3 * span)
        step = rng.uniform(-0.05, 0.05, size=7) * span
        steps = step + rng.normal(0.0, 0.02, size=(5, 7)) * span
        chains.append(np.clip(start + np.vstack([np.zeros(7), np.cumsum(steps, axis=0)]),
                              arm.q_lower, arm.q_upper))
    return chains


def _dense(traj: JointTrajectory, dt_s: float) -> tuple[np.ndarray, ...]:
    times = np.arange(0.0, traj.duration_s, dt_s)
    return traj.sample_states(times)


def test_blended_chains_pass_every_waypoint_within_all_limits(arm: RexArm) -> None:
    """Blended chains hit each waypoint exactly at its time and keep p, v, a, jerk limits (5 ms)."""
    limits = limits_of(arm)
    blended_any = 0
    dt = 0.005
    for wps in _chains(arm, 6, seed=3):
        radii = np.array([reach_radii(arm, "primary", wps[k:k + 2]) for k in range(5)])
        result, _ = plan_checked_blend(wps, limits, None, radii, 0.05)
        traj = result.trajectory
        blended_any += result.vias_blended
        np.testing.assert_allclose([traj.sample(float(t)) for t in traj.times], wps, atol=1e-9)
        p, v, a = _dense(traj, dt)
        slack = 1e-9
        assert np.all(p >= limits.q_lower - 1e-6) and np.all(p <= limits.q_upper + 1e-6)
        assert np.all(np.abs(v) <= limits.v_max + slack)
        assert np.all(np.abs(a) <= limits.a_max + slack)
        assert np.all(np.abs(np.diff(a, axis=0)) <= limits.j_max * dt + 1e-7)  # jerk
        _, v_end, a_end = traj.sample_state(traj.duration_s)
        assert np.allclose(v_end, 0.0) and np.allclose(a_end, 0.0)  # the last waypoint at rest
        assert traj.duration_s <= plan_segments(wps, limits).duration_s
    assert blended_any > 0  # the chains really were blended somewhere


def test_unchecked_blends_can_leave_the_position_limits(arm: RexArm) -> None:
    """Ruckig ignores position limits: an unchecked blend toward a limit overshoots it."""
    limits = limits_of(arm)
    wps = _roll_to_limit(arm)
    p, _, _ = _dense(plan_blended(wps, limits).trajectory, 0.005)
    assert p[:, 6].max() > arm.q_upper[6] + 0.05


def test_via_velocities_stop_where_a_joint_reverses_or_rests() -> None:
    """A joint reversing or resting across a via gets zero there; one moving on gets its mean."""
    limits = JointLimits(np.full(3, -9.0), np.full(3, 9.0), np.ones(3), np.ones(3), np.ones(3))
    wps = np.array([[0.0, 0.0, 0.0], [1.0, 1.0, 0.0], [2.0, 0.0, 1.0]])
    v = via_velocities(wps, np.array([2.0, 2.0]), limits)
    np.testing.assert_allclose(v, [[0, 0, 0], [0.5, 0, 0], [0, 0, 0]])


def _roll_to_limit(arm: RexArm) -> np.ndarray:
    """The raised arm slewing 3 rad while the tool rolls on to just short of its limit.

    Slewing sets each segment's duration, so the roll passes 3.0 rad fast and brakes late.
    """
    up = plan_motion(arm, "primary", arm.q_stow, [ToolTarget((0.76, 0.76, 0.5), DOWN)], [], [],
                     SITE)
    assert isinstance(up, MotionPlan), up
    wps = np.repeat(up.q_end[None], 4, axis=0)
    wps[:, 0] += [-1.5, -0.5, 0.5, 1.5]
    wps[:, 6] = [1.0, 2.0, 3.0, arm.q_upper[6] - 0.02]
    return wps


def test_a_blend_past_a_position_limit_stops_at_that_via_only(arm: RexArm) -> None:
    """The via before the roll limit would overshoot it moving: there the arm stops, not before."""
    limits = limits_of(arm)
    wps = _roll_to_limit(arm)
    checker = ClearanceChecker(arm, "primary", [], [], SITE)
    radii = np.array([reach_radii(arm, "primary", wps[k:k + 2]) for k in range(3)])
    result, _ = plan_checked_blend(wps, limits, checker, radii, 0.05)
    traj = result.trajectory
    assert (result.vias, result.vias_blended) == (2, 1)
    _, v, _ = traj.sample_state(float(traj.times[1]))
    assert v[0] > 0.0 and v[6] > 0.0  # passes 2.0 rad moving
    _, v, _ = traj.sample_state(float(traj.times[2]))
    assert np.allclose(v, 0.0)  # stops at 3.0 rad
    p, _, _ = _dense(traj, 0.005)
    assert p[:, 6].max() <= arm.q_upper[6] + 1e-9
    np.testing.assert_allclose([traj.sample(float(t)) for t in traj.times], wps, atol=1e-9)
    assert traj.duration_s < plan_segments(wps, limits).duration_s


def _l_pass(arm: RexArm, obstacles: list[Box], blend: bool) -> MotionPlan:
    start = plan_motion(arm, "primary", arm.q_stow, [ToolTarget((0.3, 0.3, -0.3), DOWN)], [],
                        [HOLE], SITE)
    assert isinstance(start, MotionPlan), start
    plan = plan_motion(arm, "primary", start.q_end, [ToolTarget(p, DOWN) for p in L_PASS],
                       obstacles, [HOLE], SITE, blend=blend)
    assert isinstance(plan, MotionPlan), plan
    return plan


def _closest_m(arm: RexArm, plan: MotionPlan, pole: Box) -> float:
    """Closest approach of the arm to the pole, sampled every 5 ms (exact coal distances)."""
    checker = ClearanceChecker(arm, "primary", [pole], [HOLE], SITE)
    times = np.arange(0.0, plan.duration_s, 0.005)
    return min(min(checker.distances(plan.trajectory.sample(float(t))).values()) for t in times)


def test_blended_pass_keeps_its_clearance_at_a_corner(arm: RexArm) -> None:
    """Beside a pole near the corner of an L pass the blend stops where it would come too close."""
    pole = Box(*POLE, "pole", POLE_TOLERANCE_M)
    free = _l_pass(arm, [], blend=True)  # planned without the pole: it cuts nearer
    assert free.vias_blended >= 1 and _closest_m(arm, free, pole) < POLE_TOLERANCE_M
    rest = _l_pass(arm, [pole], blend=False)
    assert _closest_m(arm, rest, pole) >= POLE_TOLERANCE_M
    kept = _l_pass(arm, [pole], blend=True)
    assert _closest_m(arm, kept, pole) >= POLE_TOLERANCE_M
    assert 1 <= kept.vias_blended < free.vias_blended  # blended elsewhere, stopped at the corner
    assert kept.duration_s < rest.duration_s
    np.testing.assert_allclose(kept.q_end, rest.q_end, atol=1e-12)
    np.testing.assert_allclose(kept.trajectory.waypoints, rest.trajectory.waypoints, atol=1e-12)


def test_rulebook_motion_key_defaults_off_and_is_checked() -> None:
    """`motion.blend_waypoints` is off unless set, and a non-boolean is one clear error."""
    # on only where a rulebook says so: keyhole (issue 12), never the paper's reproduction
    assert {n for n in shipped_names() if load_rulebook(n).motion.blend_waypoints} == {"keyhole"}
    paper = _paper_text()
    assert parse_rulebook(paper + "motion:\n  blend_waypoints: true\n", "x").motion.blend_waypoints
    with pytest.raises(RulebookError, match=r"motion\.blend_waypoints: expected true or false"):
        parse_rulebook(paper + "motion:\n  blend_waypoints: 1\n", "x")
    with pytest.raises(RulebookError, match=r"motion\.blend: expected one of blend_waypoints"):
        parse_rulebook(paper + "motion:\n  blend: true\n", "x")


def _paper_text() -> str:
    from importlib import resources

    return resources.files("rex_bt.knowledge").joinpath("paper1985.yaml").read_text()


@pytest.mark.slow
def test_paper_example_blended_is_quicker_and_still_safe(tmp_path: Path) -> None:
    """paper1985 + blend on the paper example: exposed, no strike, less simulated time."""
    rules = tmp_path / "paper1985_blend.yaml"
    rules.write_text(_paper_text() + "motion:\n  blend_waypoints: true\n")
    result = run_scenario(load_scenario(PAPER_EXAMPLE), RunConfig(rules=rules))
    record = json.loads(
        (Path(__file__).with_name("golden") / "paper1985_volume.json").read_text()
    )["stats"]
    assert result.outcome == "exposed" and result.stats.strikes == 0
    assert result.stats.target_exposed_pct == record["target_exposed_pct"]
    assert result.stats.sim_time_s < record["sim_time_s"] - 60.0


def _blend_one_by_one(wps: np.ndarray, limits: JointLimits, checker: ClearanceChecker,
                      radii: np.ndarray) -> tuple[Blended, list[tuple[ClearanceReport, int]]]:
    """plan_checked_blend as it was: every segment's clearance checked alone, in turn."""
    checked: list[tuple[object, ClearanceReport, int]] = []

    def accept(k: int, seg: object) -> bool:
        qs = segment_samples(seg, radii[k], limits.a_max, 0.05)  # type: ignore[arg-type]
        if np.any(qs < limits.q_lower - 1e-6) or np.any(qs > limits.q_upper + 1e-6):
            return False
        if deviation_m(qs, wps[k], wps[k + 1], radii[k]) > MAX_DEVIATION_M:
            return False
        rep = checker.check_path(qs)
        checked.append((seg, rep, len(qs)))
        return rep.ok

    blended = plan_blended(wps, limits, accept)
    return blended, [(rep, n) for seg in blended.trajectory.segments
                     for s, rep, n in checked if s is seg]


def _fold(reports: list[tuple[ClearanceReport, int]]) -> tuple[float, tuple[str, str], int]:
    """The closest approach over a blend's segments as motion planning folds it, and samples."""
    best, pair = np.inf, ("", "")
    for rep, _ in reports:
        if rep.min_clearance_m < best:
            best, pair = rep.min_clearance_m, rep.closest_pair
    return best, pair, sum(n for _, n in reports)


@pytest.mark.parametrize("tolerance_m", [0.0, 0.08, POLE_TOLERANCE_M, 0.2, 0.3])
def test_segments_checked_together_blend_as_checked_one_by_one(arm: RexArm,
                                                              tolerance_m: float) -> None:
    """Around the pole, at tolerances from none to refusing most vias: the same blend.

    Same segments (times and states, bit for bit), the same vias passed moving, the same
    closest approach, pair and sample count as checking each segment's clearance alone.
    """
    limits = limits_of(arm)
    start = plan_motion(arm, "primary", arm.q_stow, [ToolTarget((0.3, 0.3, -0.3), DOWN)], [],
                        [HOLE], SITE)
    assert isinstance(start, MotionPlan)
    rest = plan_motion(arm, "primary", start.q_end, [ToolTarget(p, DOWN) for p in L_PASS], [],
                       [HOLE], SITE)
    assert isinstance(rest, MotionPlan)
    wps = rest.trajectory.waypoints
    checker = ClearanceChecker(arm, "primary", [Box(*POLE, "pole", tolerance_m)], [HOLE], SITE)
    radii = np.array([reach_radii(arm, "primary", wps[k:k + 2]) for k in range(len(wps) - 1)])
    got, got_reports = plan_checked_blend(wps, limits, checker, radii, 0.05)
    want, want_reports = _blend_one_by_one(wps, limits, checker, radii)
    assert (got.vias, got.vias_blended) == (want.vias, want.vias_blended)
    assert got.trajectory.times.tobytes() == want.trajectory.times.tobytes()
    times = np.linspace(0.0, want.trajectory.duration_s, 200)
    for a, b in zip(got.trajectory.sample_states(times), want.trajectory.sample_states(times),
                    strict=True):
        assert a.tobytes() == b.tobytes()
    assert _fold(got_reports) == _fold(want_reports)


@pytest.mark.parametrize("tolerance_m", [0.05, 0.1, 0.15, 0.2])
@pytest.mark.parametrize("seed", [1, 7, 13, 14])
def test_a_chain_blends_past_a_pole_as_checked_one_by_one(arm: RexArm, seed: int,
                                                          tolerance_m: float) -> None:
    """Chains with a pole beside the middle via: the same blend as checking one by one.

    Here segments checked together are refused after others were kept; the search must go on
    from the refused one as if each had been checked alone.
    """
    limits = limits_of(arm)
    wps = _chains(arm, 1, seed)[0]
    p = arm.tool_position(wps[3], "primary")
    pole = Box((p[0] + 0.15, p[1] - 0.05, p[2] - 0.05), (p[0] + 0.25, p[1] + 0.05, p[2] + 0.05),
               "pole", tolerance_m)
    air = Box((-5.0, -5.0, -5.0), (5.0, 5.0, 0.0), "air")  # no soil: only the pole refuses
    checker = ClearanceChecker(arm, "primary", [pole], [air], SITE)
    radii = np.array([reach_radii(arm, "primary", wps[k:k + 2]) for k in range(len(wps) - 1)])
    got, got_reports = plan_checked_blend(wps, limits, checker, radii, 0.05)
    want, want_reports = _blend_one_by_one(wps, limits, checker, radii)
    assert (got.vias, got.vias_blended) == (want.vias, want.vias_blended)
    assert got.trajectory.times.tobytes() == want.trajectory.times.tobytes()
    assert _fold(got_reports) == _fold(want_reports)
