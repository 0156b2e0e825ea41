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
`robot.motion_ways`, the checked legs there `robot.motion_legs`; this module chains them into one
checked, timed path.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np

from robot.blend import Blended, plan_checked_blend
from robot.clearance import SOIL_SLACK_M, Box, ClearanceChecker, ClearanceReport
from robot.leg_sampling import reach_radii
from robot.model import RexArm
from robot.motion_legs import Way, reach_target, straight_ahead
from robot.motion_ways import ToolTarget, variants
from robot.trajectory import (
    JointLimits,
    JointTrajectory,
    check_limits,
    check_limits_at_rest,
    plan_segments,
)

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
    """Return the arm's joint limits as a JointLimits record.

    Args:
        arm: the arm model.

    Returns:
        Its position, velocity, acceleration and jerk limits per joint (one record per arm,
        kept on its context: the limits are fixed when the arm is loaded).
    """
    return arm.context.made(
        JointLimits, lambda: JointLimits(arm.q_lower, arm.q_upper, arm.v_max, arm.a_max, arm.j_max))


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
    stop_within_s: float | None = None,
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
        stop_within_s: with `blend`, a path of one straight leg per target (no detour) whose
            stopping timing lasts at most this long [s] is returned stopping, not blended (a
            caller whose pass lasts at least this long either way gains nothing from a blend).

    Returns:
        A `MotionPlan` (the checked, timed trajectory, its duration [s], q at the end, the
        closest approach and its pair), or a `MotionFailure` naming the rule that prevents the
        motion (`unreachable`, `clearance` at t_s, or a joint `limit`) and the target index.

    Raises:
        ShapeError: q_start's length is not the arm's nq.
    """
    q_start = arm.check_q(q_start)
    checker = ClearanceChecker(arm, tool, obstacles, free_space, site, soil_slack_m)
    tols = [b.tolerance_m for b in obstacles if b.tolerance_m > 0]
    step_m = max(MIN_STEP_M, min([max_step_m, *tols]))
    legs = _checked_legs(arm, tool, checker, q_start, targets, step_m, allow_detour)
    if isinstance(legs, MotionFailure):
        return legs
    if blend and stop_within_s is not None and len(legs.waypoints) == len(targets) + 1:
        stopping = _timed(arm, tool, checker, legs, step_m, limit_dt_s, False)
        if isinstance(stopping, MotionPlan) and stopping.duration_s <= stop_within_s:
            return stopping
    return _timed(arm, tool, checker, legs, step_m, limit_dt_s, blend)


@dataclass(frozen=True, eq=False)
class _Legs:
    """The checked waypoints from the start through every target, before timing."""

    waypoints: list[np.ndarray]
    q_end: np.ndarray
    samples: int  # configurations checked for clearance
    worst: ClearanceReport  # the closest approach over the straight legs and detours


def _checked_legs(
    arm: RexArm,
    tool: str,
    checker: ClearanceChecker,
    q_start: np.ndarray,
    targets: Sequence[ToolTarget],
    step_m: float,
    allow_detour: bool,
) -> _Legs | MotionFailure:
    """The waypoints through every target, each way there checked, or the first that fails."""
    waypoints, q = [q_start], q_start
    n_samples = 0
    worst = ClearanceReport(np.inf, ("", ""), None)
    i = 0
    while i < len(targets):
        # Straight legs first, as many targets at once as keep every rule (one check for all);
        # the first target that does not is then taken alone, with its detour and variants.
        ahead = straight_ahead(arm, tool, checker, q, targets[i:], step_m)
        if ahead.ends:
            waypoints += ahead.ends
            n_samples += ahead.samples
            q = ahead.ends[-1]
            if ahead.approach[0] < worst.min_clearance_m:
                worst = ClearanceReport(ahead.approach[0], ahead.approach[1], None)
            i += len(ahead.ends)
            if i == len(targets):
                break
        way = _way_alone(arm, tool, checker, q, targets[i], i, step_m, allow_detour, waypoints)
        if isinstance(way, MotionFailure):
            return way
        assert way.q_next is not None
        if way.report.min_clearance_m < worst.min_clearance_m:
            worst = way.report
        waypoints += way.legs[1:]
        n_samples += len(way.tags)
        q = way.q_next
        i += 1
    return _Legs(waypoints, q, n_samples, worst)


def _way_alone(
    arm: RexArm,
    tool: str,
    checker: ClearanceChecker,
    q: np.ndarray,
    target: ToolTarget,
    i: int,
    step_m: float,
    allow_detour: bool,
    waypoints: list[np.ndarray],
) -> Way | MotionFailure:
    """Target i from q: straight or the detour, else its first variant that plans, else why not.

    `waypoints` (the path so far) times a broken rule from the start of the motion.
    """
    way = reach_target(arm, tool, checker, q, target, step_m, allow_detour)
    if way.q_next is None:
        return MotionFailure(
            "unreachable",
            f"target {i} at {target.position_m} axis {target.axis} for {tool}: {way.why}",
            i,
            None,
        )
    if not way.ok:  # the first variant that plans, else the exact target's failure
        way = next((alt for variant in variants(arm, target)
                    if (alt := reach_target(arm, tool, checker, q, variant, step_m, allow_detour,
                                      end_clear=True)).ok), way)
    if not way.report.ok:
        return _clearance_failure(arm, waypoints, way, i)
    return way


def _clearance_failure(
    arm: RexArm, waypoints: list[np.ndarray], way: Way, i: int
) -> MotionFailure:
    """The rule `way` breaks on the way to target i, timed on the rest-to-rest path there."""
    v = way.report.violation
    assert v is not None
    seg, frac = way.tags[v.sample]
    traj = plan_segments(np.array([*waypoints, *way.legs[1:]]), limits_of(arm))
    t_s = traj.time_at_fraction(len(waypoints) - 1 + seg, frac)
    return MotionFailure(
        "clearance",
        f"{v.kind} rule broken on the way to target {i} "
        f"at t = {t_s:.2f} s: {v.pair[0]} - {v.pair[1]} distance "
        f"{v.distance_m:.3f} m, needs {v.required_m:.3f} m",
        i,
        t_s,
        v.pair,
        (tuple(map(float, way.legs[seg])), tuple(map(float, way.legs[seg + 1]))),
    )


def _timed(
    arm: RexArm,
    tool: str,
    checker: ClearanceChecker,
    legs: _Legs,
    step_m: float,
    limit_dt_s: float,
    blend: bool,
) -> MotionPlan | MotionFailure:
    """Time the checked waypoints (blended where safe), or the joint limit the timing breaks."""
    waypoints, worst, n_samples = legs.waypoints, legs.worst, legs.samples
    if blend:
        blended, worst, blend_samples = _blend(arm, tool, checker, waypoints, step_m, worst)
        n_samples += blend_samples
    else:
        blended = Blended(plan_segments(np.array(waypoints), limits_of(arm)), 0, 0)
    traj = blended.trajectory
    # A rest-to-rest plan keeps the limits between in-limit waypoints (`check_limits_at_rest`)
    check = check_limits if blended.vias_blended else check_limits_at_rest
    breach = check(traj, limits_of(arm), dt_s=limit_dt_s)
    if breach is not None and blended.vias_blended:
        # A moving segment overshot a position limit between the blend's own samples (a joint
        # braking onto a via at its limit). Stopping at every via cannot: a rest-to-rest segment
        # stays on the straight, checked leg between two in-limit waypoints.
        blended = Blended(plan_segments(np.array(waypoints), limits_of(arm)), blended.vias, 0)
        traj, worst = blended.trajectory, legs.worst
        breach = check_limits_at_rest(traj, limits_of(arm), dt_s=limit_dt_s)
    if breach is not None:
        return MotionFailure(
            "limit",
            f"joint {arm.joint_names[breach.joint]} {breach.quantity} "
            f"{breach.value:.4f} beyond {breach.bound:.4f} at t = {breach.t_s:.2f} s",
            None,
            breach.t_s,
        )
    return MotionPlan(
        traj, traj.duration_s, legs.q_end.copy(), worst.min_clearance_m, worst.closest_pair,
        n_samples, blended.vias, blended.vias_blended,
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
