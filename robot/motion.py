"""Tool targets -> one checked, timed joint trajectory (IK + ruckig timing + sampled clearance).

Each leg is a straight line in joint space (rest-to-rest, phase-synchronised ruckig segments), so
clearance is checked on that line at a spacing that bounds how far any point of the arm moves
between two samples. A leg that breaks a clearance rule is retried once as a detour the way an
excavator operator would move: lift the tool straight up to a safe height, traverse, lower.

A target may allow its axis a small tilt (`ToolTarget.axis_tolerance_rad`, set by the tools' local
planners): when the exact axis puts the arm in soil or the way there fails, the axis is tilted a
degree at a time, first in the arm's vertical plane (which moves the wrist, and so the telescope,
toward or away from the truck), then across it, and the first tilt that plans is used. Deep in a
hole next to its far wall the telescope is at its full extension and still ~22 deg off vertical,
so only a tilted tool keeps it out of the wall. Likewise a target may slide sideways up to
`ToolTarget.slide_m` per site axis (a pass narrower than the tool's cut is covered wherever the
tool stands within that slack): tried after the tilts, the exact axis kept.

Asked to blend, the checked waypoints are then passed moving (`robot.blend`): each moving segment
leaves the straight leg, so it is sampled and checked again, and where it fails the arm stops.
A blend the plan's sampled limit check still refuses (a joint braking onto a via at its limit
can pass it between the blend's samples) gives way to stopping at every via.

One target's own ways (its IK answer, the detour, the tilted and slid variants) are
`robot.motion_ways`; this module chains them into one checked path.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np

from robot.blend import Blended, plan_checked_blend
from robot.clearance import SOIL_SLACK_M, Approach, Box, ClearanceChecker, ClearanceReport
from robot.leg_sampling import leg_samples, reach_radii
from robot.model import RexArm
from robot.motion_ways import ToolTarget, detour, solve_target, variants
from robot.spacing import even_steps
from robot.trajectory import JointLimits, JointTrajectory, check_limits, plan_segments

MAX_STEP_M = 0.05  # largest displacement of any arm point between clearance samples [m]
MIN_STEP_M = 0.01  # floor, so a zero tolerance does not mean infinitely many samples [m]


@dataclass(frozen=True, eq=False)
class MotionPlan:
    """A checked, timed trajectory; min_clearance_m is to the closest buried box (inf if none)."""

    trajectory: JointTrajectory
    duration_s: float
    q_end: np.ndarray
    min_clearance_m: float
    closest_pair: tuple[str, str]
    samples: int = 0  # configurations checked for clearance
    vias: int = 0  # interior waypoints (counted when blending was asked for)
    vias_blended: int = 0  # of which passed moving; the others are stops


@dataclass(frozen=True)
class MotionFailure:
    """Why no plan: an unreachable target, a clearance rule broken at t_s, or a joint limit."""

    reason: Literal["unreachable", "clearance", "limit"]
    message: str
    target_index: int | None
    t_s: float | None
    pair: tuple[str, str] | None = None
    leg: tuple[tuple[float, ...], tuple[float, ...]] | None = None  # where a rule broke: q, q'


def limits_of(arm: RexArm) -> JointLimits:
    """Return the arm's joint limits as a JointLimits record."""
    return JointLimits(arm.q_lower, arm.q_upper, arm.v_max, arm.a_max, arm.j_max)


@dataclass(frozen=True, eq=False)
class _Way:
    """One target's IK answer and the checked legs there (q_next None: IK failed, `why`)."""

    q_next: np.ndarray | None
    why: str
    report: ClearanceReport
    tags: list[tuple[int, float]]  # each sample's (leg, fraction)
    legs: list[np.ndarray]

    @property
    def ok(self) -> bool:
        """IK converged and the way there keeps every clearance rule."""
        return self.q_next is not None and self.report.ok


def _reach(
    arm: RexArm,
    tool: str,
    checker: ClearanceChecker,
    q: np.ndarray,
    target: ToolTarget,
    step_m: float,
    allow_detour: bool,
    end_clear: bool = False,
) -> _Way:
    """IK for one target and a checked way there (straight, else the detour).

    With `end_clear`, a target whose configuration already breaks a rule is given up at once
    (no way there can be clear): how the tilted and slid variants are tried.
    """
    q_next, why = solve_target(arm, tool, target, q)
    if why:
        return _Way(None, why, ClearanceReport(np.inf, ("", ""), None), [], [])
    if end_clear:
        end = checker.check(q_next)
        if not end.ok:
            return _Way(q_next, "", end, [], [])
    legs = [q, q_next]
    rep, leg_qs = _check_legs(arm, tool, checker, legs, step_m)
    if not rep.ok and allow_detour:
        around = detour(arm, tool, q, target, q_next)
        if around is not None:
            rep2, leg_qs2 = _check_legs(arm, tool, checker, [q, *around], step_m)
            if rep2.ok:
                rep, leg_qs, legs = rep2, leg_qs2, [q, *around]
    return _Way(q_next, "", rep, leg_qs, legs)


@dataclass(frozen=True, eq=False)
class _Ahead:
    """Targets reached in turn by straight legs that keep every rule, checked as one path."""

    ends: list[np.ndarray]  # q at each of them
    samples: int  # configurations checked on the way
    approach: Approach  # the closest approach to a buried box over those legs


def _straight_ahead(
    arm: RexArm,
    tool: str,
    checker: ClearanceChecker,
    q: np.ndarray,
    targets: Sequence[ToolTarget],
    step_m: float,
) -> _Ahead:
    """The leading targets whose straight legs from q keep every rule, found with one check.

    IK runs target by target, each from the last answer, until one fails; their straight legs
    are checked together and kept up to the first that breaks a rule. Each kept leg has the
    answer `_reach` gives it alone (`ClearanceChecker.check_in_turn`), so the plan is
    the one target-by-target planning makes, with one culling pass instead of one per target.
    """
    ends: list[np.ndarray] = []
    legs: list[np.ndarray] = []
    q_at = q
    for target in targets:
        q_next, why = solve_target(arm, tool, target, q_at)
        if why:
            break
        legs.append(leg_samples(arm, tool, q_at, q_next, step_m)[1:])
        ends.append(q_next)
        q_at = q_next
    if not ends:
        return _Ahead([], 0, (np.inf, ("", "")))
    kept, rep = checker.check_in_turn(legs)
    if kept == 0:
        return _Ahead([], 0, (np.inf, ("", "")))
    return _Ahead(ends[:kept], sum(len(leg) for leg in legs[:kept]), rep.at_marks[kept - 1])



def plan_motion(
    arm: RexArm,
    tool: str,
    q_start: np.ndarray,
    targets: Sequence[ToolTarget],
    obstacles: Sequence[Box],
    free_space: Sequence[Box],
    site: Box,
    max_step_m: float = MAX_STEP_M,
    allow_detour: bool = True,
    limit_dt_s: float = 0.1,
    blend: bool = False,
    soil_slack_m: float = SOIL_SLACK_M,
) -> MotionPlan | MotionFailure:
    """Plan q_start -> targets[0] -> ... as one trajectory, or say which rule prevents it.

    With `blend`, the checked waypoints are passed moving where the blended path still keeps
    every clearance rule and position limit (`robot.blend`), else the arm stops there.

    Args:
        arm: the arm model (its joint limits and the mounted tools' geometry).
        tool: the mounted tool, `scanner` | `primary` | `secondary`; only its geometry is checked.
        q_start: the joint configuration the motion starts from [rad, m].
        targets: the tool poses to reach in order (`ToolTarget`: cutting point in the site frame
            [m], working axis, and how far each may tilt or slide when the exact pose fails).
        obstacles: buried boxes the arm must clear, each by its own `tolerance_m` [m].
        free_space: boxes excavated so far (with the pass under way): the unexcavated soil
            the links must clear is the ground near the site minus these.
        site: the site box [m] (below ground near it is soil).
        max_step_m: the largest displacement of any arm point between clearance samples [m]
            (smaller where an obstacle's tolerance is smaller, never below MIN_STEP_M).
        allow_detour: when the straight leg breaks a rule, try lifting the tool to a safe
            height, across, and down to the target.
        limit_dt_s: the sampling step of the joint-limit check along the timed trajectory [s].
        blend: pass waypoints moving where it is safe (`motion.blend_waypoints`), else stop.
        soil_slack_m: how deep an arm link may graze the soil [m] (deeper: to ask where the
            links would pass if the hole were wider, `robot.graze`).

    Returns:
        A `MotionPlan` (the checked, timed trajectory, its duration [s], q at the end, the
        closest approach and its pair), or a `MotionFailure` naming the rule that prevents the
        motion (`unreachable`, `clearance` at t_s, or a joint `limit`) and the target index.
    """
    q_start = arm.check_q(q_start)
    checker = ClearanceChecker(arm, tool, obstacles, free_space, site, soil_slack_m)
    tols = [b.tolerance_m for b in obstacles if b.tolerance_m > 0]
    step_m = max(MIN_STEP_M, min([max_step_m, *tols]))
    waypoints, q = [q_start], q_start
    n_samples = 0
    worst = ClearanceReport(np.inf, ("", ""), None)
    i = 0
    while i < len(targets):
        # Straight legs first, as many targets at once as keep every rule (one check for all);
        # the first target that does not is then taken alone, with its detour and variants.
        ahead = _straight_ahead(arm, tool, checker, q, targets[i:], step_m)
        if ahead.ends:
            waypoints += ahead.ends
            n_samples += ahead.samples
            q = ahead.ends[-1]
            if ahead.approach[0] < worst.min_clearance_m:
                worst = ClearanceReport(ahead.approach[0], ahead.approach[1], None)
            i += len(ahead.ends)
            if i == len(targets):
                break
        target = targets[i]
        way = _reach(arm, tool, checker, q, target, step_m, allow_detour)
        if way.q_next is None:
            return MotionFailure(
                "unreachable",
                f"target {i} at {target.position_m} axis {target.axis} for {tool}: {way.why}",
                i,
                None,
            )
        if not way.ok:  # the first variant that plans, else the exact target's failure
            way = next((alt for variant in variants(arm, target)
                        if (alt := _reach(arm, tool, checker, q, variant, step_m, allow_detour,
                                          end_clear=True)).ok), way)
        q_next, rep, leg_qs, legs = way.q_next, way.report, way.tags, way.legs
        assert q_next is not None
        first_segment = len(waypoints) - 1
        if not rep.ok:
            assert rep.violation is not None
            seg, frac = leg_qs[rep.violation.sample]
            traj = plan_segments(np.array([*waypoints, *legs[1:]]), limits_of(arm))
            t_s = traj.time_at_fraction(first_segment + seg, frac)
            v = rep.violation
            return MotionFailure(
                "clearance",
                f"{v.kind} rule broken on the way to target {i} "
                f"at t = {t_s:.2f} s: {v.pair[0]} - {v.pair[1]} distance "
                f"{v.distance_m:.3f} m, needs {v.required_m:.3f} m",
                i,
                t_s,
                v.pair,
                (tuple(map(float, legs[seg])), tuple(map(float, legs[seg + 1]))),
            )
        if rep.min_clearance_m < worst.min_clearance_m:
            worst = rep
        waypoints += legs[1:]
        n_samples += len(leg_qs)
        q = q_next
        i += 1
    legs_worst = worst
    if blend:
        blended, worst, blend_samples = _blend(arm, tool, checker, waypoints, step_m, worst)
        n_samples += blend_samples
    else:
        blended = Blended(plan_segments(np.array(waypoints), limits_of(arm)), 0, 0)
    traj = blended.trajectory
    breach = check_limits(traj, limits_of(arm), dt_s=limit_dt_s)
    if breach is not None and blended.vias_blended:
        # A moving segment overshot a position limit between the blend's own samples (a joint
        # braking onto a via at its limit). Stopping at every via cannot: a rest-to-rest segment
        # stays on the straight, checked leg between two in-limit waypoints.
        blended = Blended(plan_segments(np.array(waypoints), limits_of(arm)), blended.vias, 0)
        traj, worst = blended.trajectory, legs_worst
        breach = check_limits(traj, limits_of(arm), dt_s=limit_dt_s)
    if breach is not None:
        return MotionFailure(
            "limit",
            f"joint {arm.joint_names[breach.joint]} {breach.quantity} "
            f"{breach.value:.4f} beyond {breach.bound:.4f} at t = {breach.t_s:.2f} s",
            None,
            breach.t_s,
        )
    return MotionPlan(
        traj, traj.duration_s, q.copy(), worst.min_clearance_m, worst.closest_pair, n_samples,
        blended.vias, blended.vias_blended,
    )


def _blend(
    arm: RexArm,
    tool: str,
    checker: ClearanceChecker,
    waypoints: list[np.ndarray],
    step_m: float,
    worst: ClearanceReport,
) -> tuple[Blended, ClearanceReport, int]:
    """Blend the checked waypoints; the closest approach over the legs and moving segments.

    The straight legs are the fallback, so their approach stays in (conservative).
    """
    radii = np.array([reach_radii(arm, tool, waypoints[k:k + 2])
                      for k in range(len(waypoints) - 1)])
    blended, reports = plan_checked_blend(
        np.array(waypoints), limits_of(arm), checker, radii, step_m
    )
    for rep, _ in reports:
        if rep.min_clearance_m < worst.min_clearance_m:
            worst = rep
    return blended, worst, sum(n for _, n in reports)


def _check_legs(
    arm: RexArm, tool: str, checker: ClearanceChecker, legs: list[np.ndarray], step_m: float
) -> tuple[ClearanceReport, list[tuple[int, float]]]:
    """Sample the straight joint legs and check them all in one path; each sample's (leg, fraction).

    A leg's first sample is its start (the previous leg's end), so it is left out.
    """
    tags: list[tuple[int, float]] = []
    samples: list[np.ndarray] = []
    for k in range(len(legs) - 1):
        qs = leg_samples(arm, tool, legs[k], legs[k + 1], step_m)
        fracs = even_steps(0.0, 1.0, len(qs))
        tags += [(k, f) for f in fracs[1:].tolist()]
        samples.append(qs[1:])
    rep = checker.check_path(np.concatenate(samples))
    return rep, tags
