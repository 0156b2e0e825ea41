"""Blended joint trajectories: chained ruckig segments that pass interior waypoints moving.

Ruckig Community solves waypoint problems only through its cloud API (never used here), but one
offline problem may end at a non-zero velocity. So every interior waypoint (a via) gets a joint
velocity from the rest-to-rest timing, and each segment is one calculate() from the previous
segment's end state to the next via's (position, velocity, zero acceleration); the last waypoint
is reached at rest. Ruckig keeps velocity, acceleration and jerk within their limits; the
position limits (ignored by ruckig Community) and clearance are the caller's `accept` check.

A blended segment leaves the straight joint line the rest-to-rest checks covered. A segment's
end velocities (multiples of the via's, and a stop) are tried quickest first; if the check
refuses them all, its start via is stopped too and the segment before it redone. A segment
between two stops is the rest-to-rest one (already checked), so the search ends, and a result
that is not faster than rest to rest is replaced by rest to rest.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from ruckig import Trajectory

from robot.blend_search import (
    STATIONARY,
    V_MARGIN,
    VIA_SCALES,
    SegmentCheck,
    SegmentChecks,
    ViaSearch,
    via_velocities,
)
from robot.clearance import ClearanceChecker, ClearanceReport
from robot.spacing import even_floats
from robot.trajectory import JointLimits, JointTrajectory, plan_segments

__all__ = ["COARSE_DT_S", "MAX_DEVIATION_M", "STATIONARY", "VIA_SCALES", "V_MARGIN", "Blended",
           "SegmentCheck", "SegmentChecks", "deviation_m", "plan_blended", "plan_checked_blend",
           "segment_samples", "via_velocities"]  # the search's names live in robot.blend_search
COARSE_DT_S = 0.1  # first sampling of a segment, refined to the displacement bound [s]
# A blended segment keeps every arm point within this of the straight leg's path (bounded as in
# `deviation_m`): the checks hold anywhere, but the pass should go where it was planned [m].
MAX_DEVIATION_M = 0.1


@dataclass(frozen=True, eq=False)
class Blended:
    """A trajectory through waypoints, and how many of its interior vias it passes moving."""

    trajectory: JointTrajectory
    vias: int  # interior waypoints
    vias_blended: int  # of which passed with a non-zero velocity


def plan_blended(
    waypoints: np.ndarray,
    limits: JointLimits,
    accept: SegmentCheck | None = None,
    checks: SegmentChecks | None = None,
) -> Blended:
    """Time waypoints passing each via moving where `accept` allows, else stopping there.

    With `checks` instead, the quickest segment passing its cheap rules is taken on trust and
    the costly rule checked for the run of such segments at once, before any stop is decided
    and at the end; from the first refused one, the search goes on as if checked one by one,
    so the blend is the one `accept` (cheap rules and then the costly one) gives.

    Args:
        waypoints: configurations to pass in order (N, dof) [rad, m]; the ends at rest.
        limits: the joints' velocity, acceleration and jerk limits (ruckig's) and positions.
        accept: a moving segment's rules, asked of each candidate (None: every one passes).
        checks: instead of `accept`, the rules with the costly one checked for several.

    Returns:
        The blend: its trajectory, its vias and how many it passes moving (the rest-to-rest
        trajectory, with none passed moving, when blending is not quicker).

    Raises:
        TrajectoryError: ruckig refused a rest-to-rest segment (`plan_segments`).
    """
    wps = np.asarray(waypoints, dtype=float)
    rest = plan_segments(wps, limits)
    n = len(wps)
    if n < 3:
        return Blended(rest, 0, 0)
    search = ViaSearch(wps, rest, limits, accept, checks)
    segments = search.run()
    blended = JointTrajectory(wps, segments)
    used = search.used
    n_blended = int(np.count_nonzero(used[1:-1].any(axis=1)))  # vias passed moving
    if n_blended == 0 or blended.duration_s >= rest.duration_s:
        return Blended(rest, n - 2, 0)
    return Blended(blended, n - 2, n_blended)


def segment_samples(
    seg: Trajectory, radii: np.ndarray, a_max: np.ndarray, step_m: float
) -> np.ndarray:
    """Configurations along a ruckig segment (its start left out, its end included).

    No arm point moves more than step_m between two: inside a coarse interval dt a joint's speed
    is at most (|v0| + |v1| + a_max * dt) / 2 (it changes at most at a_max from either end), so
    a part of the interval dt / m long moves it at most dt / m times that, times `radii` (per
    joint, how far an arm point can be from its axis; 1 for prismatic joints); each interval
    is split into the m parts that fit. (Session 10: the bound was the interval's whole path,
    dt * (mean end speed + a_max * dt / 4), split evenly in time, which bounds the interval but
    not each part: a part could move up to twice step_m.)

    Args:
        seg: the ruckig segment.
        radii: per joint, the farthest an arm point is from its axis [m] (1 if prismatic).
        a_max: per joint, the acceleration limit [/s^2].
        step_m: the largest displacement of any arm point between two samples [m].

    Returns:
        (M, dof) configurations [rad, m], the segment's end the last.
    """
    duration = float(seg.duration)
    n = max(2, math.ceil(duration / COARSE_DT_S) + 1)
    # The times as floats (even_floats is even_steps, i.e. linspace, bit for bit).
    edges = even_floats(0.0, duration, n)
    at_time = seg.at_time
    states = [at_time(t) for t in edges]  # (position, velocity, acceleration) at each edge
    speed = np.abs(np.array([state[1] for state in states], dtype=float))
    dt = duration / (n - 1)
    moved = dt * (0.5 * (speed[:-1] + speed[1:] + a_max * dt))  # each part's bound, times m
    # math.ceil of each float is np.ceil's integer, so max(1, ...) is the splits' np.maximum
    per_step = (moved @ radii / step_m).tolist()
    # A few samples per coarse interval. Each interval's last time is its end edge exactly,
    # whose position is already known. (One flat list of floats, reshaped: numpy converts it
    # faster than a list of rows.)
    out: list[float] = []
    for i, x in enumerate(per_step):
        if x > 1.0:  # = math.ceil(x) > 1, more than one sample in this interval
            for t in even_floats(edges[i], edges[i + 1], math.ceil(x) + 1)[1:-1]:
                out += at_time(t)[0]
        out += states[i + 1][0]
    return np.array(out, dtype=float).reshape(-1, len(radii))


def deviation_m(qs: np.ndarray, q0: np.ndarray, q1: np.ndarray, radii: np.ndarray) -> float:
    """A bound on how far any arm point at the configurations qs is from the leg q0 -> q1 [m].

    Each configuration is compared with the nearest point of the joint-space segment; its joint
    offsets times `radii` (as in `segment_samples`) bound the arm's displacement.

    Args:
        qs: configurations (M, dof) [rad, m].
        q0: the leg's start [rad, m].
        q1: the leg's end [rad, m].
        radii: per joint, as in `segment_samples` [m].

    Returns:
        The bound [m] (0 for no configurations).
    """
    d = q1 - q0
    return _deviation_along(qs, q0, d, float(d @ d), radii)


def _deviation_along(qs: np.ndarray, q0: np.ndarray, d: np.ndarray, dd: float,
                     radii: np.ndarray) -> float:
    """`deviation_m` from q0 along d = q1 - q0, whose squared length is dd."""
    # np.minimum(np.maximum(...)) is np.clip's definition, without its dispatch
    s = np.minimum(np.maximum((qs - q0) @ d / dd, 0.0), 1.0) if dd > 0 else np.zeros(len(qs))
    off = qs - (q0 + s[:, None] * d)
    return float((np.abs(off) @ radii).max(initial=0.0))


class _Checks:
    """plan_checked_blend's rules: limits and deviation per segment, clearance for a run of them.

    Each checked segment is recorded with a report whose closest approach is that over the run
    up to its end (`check_path` marks): folded over a blend's segments in order, as motion
    planning folds them, it gives what their own reports give.
    """

    def __init__(self, waypoints: np.ndarray, limits: JointLimits,
                 checker: ClearanceChecker | None, radii: np.ndarray, step_m: float,
                 max_deviation_m: float,
                 checked: list[tuple[Trajectory, ClearanceReport, int]]) -> None:
        self.waypoints, self.limits, self.checker = waypoints, limits, checker
        self.radii, self.step_m, self.max_deviation_m = radii, step_m, max_deviation_m
        self.checked = checked
        slack = 1e-6  # as check_limits
        self._q_low, self._q_high = limits.q_lower - slack, limits.q_upper + slack
        # Each leg's direction and its squared length, made when first asked (as deviation_m).
        self._legs: dict[int, tuple[np.ndarray, float]] = {}

    def samples(self, k: int, seg: Trajectory) -> np.ndarray | None:
        """The segment's samples, or None past a position limit or too far off its leg."""
        qs = segment_samples(seg, self.radii[k], self.limits.a_max, self.step_m)
        if ((qs < self._q_low) | (qs > self._q_high)).any():
            return None  # ruckig Community ignores position limits
        leg = self._legs.get(k)
        if leg is None:
            d = self.waypoints[k + 1] - self.waypoints[k]
            leg = self._legs[k] = (d, float(d @ d))
        if _deviation_along(qs, self.waypoints[k], *leg, self.radii[k]) > self.max_deviation_m:
            return None
        return qs

    def clear(self, pending: list[tuple[int, Trajectory, np.ndarray]]) -> int:
        """Clearance of the segments as one path; how many keep it before the first refused."""
        if self.checker is None:
            for _, seg, qs in pending:
                self.checked.append((seg, ClearanceReport(np.inf, ("", ""), None), len(qs)))
            return len(pending)
        kept, rep = self.checker.check_in_turn([qs for _, _, qs in pending])
        for t, (_, seg, qs) in enumerate(pending[:kept]):
            best, pair = rep.at_marks[t]
            self.checked.append((seg, ClearanceReport(best, pair, None), len(qs)))
        if kept < len(pending):
            self.checked.append((pending[kept][1], rep, len(pending[kept][2])))
        return kept


def plan_checked_blend(
    waypoints: np.ndarray,
    limits: JointLimits,
    checker: ClearanceChecker | None,
    radii: np.ndarray,
    step_m: float,
    max_deviation_m: float = MAX_DEVIATION_M,
) -> tuple[Blended, list[tuple[ClearanceReport, int]]]:
    """Blend, each moving segment sampled for its deviation, position limits, `checker`'s rules.

    (No checker: the limits and the deviation only, for configurations clearance does not see.)

    Returns the blend and, for each of its moving segments, the clearance report and the number
    of samples checked. `radii` has one row per segment and, like `step_m`, is as in
    `segment_samples`.

    Args:
        waypoints: checked configurations to pass in order (N, dof) [rad, m].
        limits: the joints' limits (ruckig's, and the positions the samples must keep).
        checker: the clearance rules, or None.
        radii: (N - 1, dof) per segment and joint, as in `segment_samples` [m].
        step_m: the largest displacement of any arm point between samples [m].
        max_deviation_m: how far any arm point may leave the straight leg's path [m].

    Returns:
        The blend, and per moving segment its clearance report and number of samples.

    Raises:
        TrajectoryError: ruckig refused a rest-to-rest segment (`plan_segments`).
    """
    checked: list[tuple[Trajectory, ClearanceReport, int]] = []
    blended = plan_blended(waypoints, limits, checks=_Checks(
        waypoints, limits, checker, radii, step_m, max_deviation_m, checked))
    kept = [(rep, n) for seg in blended.trajectory.segments for s, rep, n in checked if s is seg]
    return blended, kept
