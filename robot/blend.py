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

from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol

import numpy as np
from ruckig import InputParameter, Result, Ruckig, RuckigError, Synchronization, Trajectory

from robot.clearance import ClearanceChecker, ClearanceReport
from robot.spacing import even_floats, even_steps
from robot.trajectory import JointLimits, JointTrajectory, plan_segments

# A via's heuristic velocity is tried at these multiples, and a stop, quickest first: the mean
# slope of a short rest-to-rest segment is well below the speed it could be passed at.
VIA_SCALES = (3.0, 2.0, 1.5, 1.0, 0.5)
STATIONARY = 1e-4  # a joint moving less than this on either side of a via stops there [rad, m]
V_MARGIN = 0.999  # via velocities stay this share inside max_velocity (a valid ruckig target)
COARSE_DT_S = 0.1  # first sampling of a segment, refined to the displacement bound [s]
# A blended segment keeps every arm point within this of the straight leg's path (bounded as in
# `deviation_m`): the checks hold anywhere, but the pass should go where it was planned [m].
MAX_DEVIATION_M = 0.1

# accept(segment index, the ruckig segment) -> whether it keeps the caller's rules
SegmentCheck = Callable[[int, Trajectory], bool]


@dataclass(frozen=True, eq=False)
class Blended:
    """A trajectory through waypoints, and how many of its interior vias it passes moving."""

    trajectory: JointTrajectory
    vias: int  # interior waypoints
    vias_blended: int  # of which passed with a non-zero velocity


def via_velocities(
    waypoints: np.ndarray, durations_s: np.ndarray, limits: JointLimits
) -> np.ndarray:
    """Per waypoint and joint, the velocity to pass it with; the first and last rows are zero.

    The standard heuristic: the mean of the two neighbouring segments' slopes (displacement over
    rest-to-rest duration), zero where the joint reverses or barely moves on either side.
    """
    wps = np.asarray(waypoints, dtype=float)
    v = np.zeros_like(wps)
    if len(wps) < 3:
        return v
    d = np.diff(wps, axis=0)
    t = np.asarray(durations_s, dtype=float)[:, None]
    slopes = np.divide(d, t, out=np.zeros_like(d), where=t > 0)
    before, after = slopes[:-1], slopes[1:]
    moving = (np.abs(d[:-1]) > STATIONARY) & (np.abs(d[1:]) > STATIONARY) & (before * after > 0)
    cap = V_MARGIN * limits.v_max
    v[1:-1] = np.clip(np.where(moving, 0.5 * (before + after), 0.0), -cap, cap)
    return v


class _Solver:
    """One ruckig problem per call, with the limits and synchronisation of `plan_segments`."""

    def __init__(self, limits: JointLimits, dof: int):
        self.otg = Ruckig(dof)
        self.inp = InputParameter(dof)
        self.inp.max_velocity = limits.v_max.tolist()
        self.inp.max_acceleration = limits.a_max.tolist()
        self.inp.max_jerk = limits.j_max.tolist()
        # Phase where the end states allow a straight joint line (rest to rest), else ruckig falls
        # back to time synchronisation by itself.
        self.inp.synchronization = Synchronization.Phase
        self.zero = [0.0] * dof

    def segment(
        self, q0: np.ndarray, v0: np.ndarray, q1: np.ndarray, v1: np.ndarray
    ) -> Trajectory | None:
        inp = self.inp
        inp.current_position, inp.current_velocity = q0.tolist(), v0.tolist()
        inp.target_position, inp.target_velocity = q1.tolist(), v1.tolist()
        inp.current_acceleration = inp.target_acceleration = self.zero
        traj = Trajectory(len(self.zero))
        try:
            result = self.otg.calculate(inp, traj)
        except RuckigError:  # an input it rejects outright is a segment it cannot plan
            return None
        return traj if result == Result.Working else None


def _ranked(
    solver: _Solver,
    wps: np.ndarray,
    k: int,
    v0: np.ndarray,
    ends: list[np.ndarray],
    rest: tuple[Trajectory, ...],
) -> list[tuple[Trajectory, np.ndarray]]:
    """Segment k from velocity v0 to each end velocity (and to rest), the quickest first.

    Quickest counts this segment and the next one from its end to rest, so a via is not rushed
    into at a speed the arm then has to shed. From rest to rest it is the rest-to-rest segment.
    """
    zero = np.zeros_like(v0)
    found: list[tuple[float, int, Trajectory, np.ndarray]] = []
    starts_moving = bool(v0.any())  # asked once, not per candidate (numpy's any is slow)
    for i, v1 in enumerate([*ends, zero]):
        ends_moving = i < len(ends) and bool(v1.any())  # the last, zero, is rest
        seg = (rest[k] if not starts_moving and not ends_moving
               else solver.segment(wps[k], v0, wps[k + 1], v1))
        if seg is None:
            continue
        cost = float(seg.duration)
        if k + 2 < len(wps) and ends_moving:
            ahead = solver.segment(wps[k + 1], v1, wps[k + 2], zero)
            cost += float(ahead.duration) if ahead is not None else np.inf
        elif k + 2 < len(wps):
            cost += float(rest[k + 1].duration)
        found.append((cost, i, seg, v1))
    found.sort(key=lambda c: (c[0], c[1]))
    return [(seg, v1) for _, _, seg, v1 in found]


class SegmentChecks(Protocol):
    """A caller's rules for moving segments, with the costly one checked for several at once."""

    def samples(self, k: int, seg: Trajectory) -> np.ndarray | None:
        """Segment k's configurations to check, or None when a cheap rule refuses it already."""

    def clear(self, pending: list[tuple[int, Trajectory, np.ndarray]]) -> int:
        """How many of the segments, in order, keep the costly rule; each checked is recorded.

        Each segment's answer must be the one it gets alone (the first refused one decides).
        """


@dataclass(frozen=True, eq=False)
class _Pending:
    """A segment chosen before its costly check: where it went and what else was ranked."""

    k: int
    pos: int  # its index in the segment list
    ranked: list[tuple[Trajectory, np.ndarray]]
    index: int  # its place in `ranked`
    samples: np.ndarray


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
    """
    wps = np.asarray(waypoints, dtype=float)
    rest = plan_segments(wps, limits)
    n = len(wps)
    if n < 3:
        return Blended(rest, 0, 0)
    wanted = via_velocities(wps, np.diff(rest.times), limits)
    stopped = [not wanted[i].any() for i in range(n)]
    stopped[0] = stopped[-1] = True
    used = np.zeros_like(wps)
    solver = _Solver(limits, wps.shape[1])
    rest_segments = rest.segments
    cap = V_MARGIN * limits.v_max
    low_cap = -cap
    segments: list[Trajectory] = []
    pending: list[_Pending] = []
    resume: tuple[list[tuple[Trajectory, np.ndarray]], int] | None = None
    k = 0

    def refused_pending() -> _Pending | None:
        """Check the pending segments; the first refused one (the later ones are dropped)."""
        if not pending or checks is None:
            return None
        kept = checks.clear([(p.k, segments[p.pos], p.samples) for p in pending])
        refused = pending[kept] if kept < len(pending) else None
        pending.clear()
        return refused

    while k < n - 1 or pending:
        if k == n - 1:  # the end: what was taken on trust is checked now
            refused = refused_pending()
            if refused is None:
                break
            del segments[refused.pos:]
            k, resume = refused.k, (refused.ranked, refused.index + 1)
            continue
        if resume is not None:
            ranked, first = resume
            resume = None
        else:
            # np.minimum(np.maximum(...)) is np.clip's definition, without its dispatch
            ends = [] if stopped[k + 1] else [
                np.minimum(np.maximum(s * wanted[k + 1], low_cap), cap) for s in VIA_SCALES]
            ranked, first = _ranked(solver, wps, k, used[k], ends, rest_segments), 0
        chosen: tuple[Trajectory, np.ndarray] | None = None
        for i in range(first, len(ranked)):
            seg, v1 = ranked[i]
            if seg is rest_segments[k] or (checks is None and (accept is None or accept(k, seg))):
                chosen = seg, v1
                break
            if checks is not None:
                qs = checks.samples(k, seg)
                if qs is not None:
                    pending.append(_Pending(k, len(segments), ranked, i, qs))
                    chosen = seg, v1
                    break
        if chosen is None:  # even a stop at k + 1 fails: the speed through via k is the cause
            refused = refused_pending()  # a stop is decided on checked segments only
            if refused is not None:
                del segments[refused.pos:]
                k, resume = refused.k, (refused.ranked, refused.index + 1)
                continue
            stopped[k] = True
            used[k] = 0.0
            segments.pop()
            k -= 1
            continue
        segments.append(chosen[0])
        used[k + 1] = chosen[1]
        k += 1
    blended = JointTrajectory(wps, segments)
    n_blended = int(sum(bool(used[i].any()) for i in range(1, n - 1)))
    if n_blended == 0 or blended.duration_s >= rest.duration_s:
        return Blended(rest, n - 2, 0)
    return Blended(blended, n - 2, n_blended)


def segment_samples(
    seg: Trajectory, radii: np.ndarray, a_max: np.ndarray, step_m: float
) -> np.ndarray:
    """Configurations along a ruckig segment (its start left out, its end included).

    No arm point moves more than step_m between two: over a coarse interval dt a joint moves at
    most dt * (mean of its end speeds + a_max * dt / 4) (its speed changes at most at a_max),
    times `radii` (per joint, how far an arm point can be from its axis; 1 for prismatic
    joints), and each interval is split to fit.
    """
    duration = float(seg.duration)
    n = max(2, int(np.ceil(duration / COARSE_DT_S)) + 1)
    edges = even_steps(0.0, duration, n).tolist()
    at_time = seg.at_time
    speed = np.abs(np.array([at_time(t)[1] for t in edges], dtype=float))
    dt = duration / (n - 1)
    moved = dt * (0.5 * (speed[:-1] + speed[1:]) + 0.25 * a_max * dt)
    splits = np.maximum(1, np.ceil(moved @ radii / step_m)).astype(int)
    # the times as floats (even_floats is even_steps bit for bit): a few per coarse interval
    times: list[float] = []
    for i, m in enumerate(splits.tolist()):
        times += even_floats(edges[i], edges[i + 1], m + 1)[1:]
    return np.array([at_time(t)[0] for t in times], dtype=float)


def deviation_m(qs: np.ndarray, q0: np.ndarray, q1: np.ndarray, radii: np.ndarray) -> float:
    """A bound on how far any arm point at the configurations qs is from the leg q0 -> q1 [m].

    Each configuration is compared with the nearest point of the joint-space segment; its joint
    offsets times `radii` (as in `segment_samples`) bound the arm's displacement.
    """
    d = q1 - q0
    dd = float(d @ d)
    s = np.clip((qs - q0) @ d / dd, 0.0, 1.0) if dd > 0 else np.zeros(len(qs))
    off = qs - (q0 + s[:, None] * d)
    return float(np.max(np.abs(off) @ radii, initial=0.0))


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

    def samples(self, k: int, seg: Trajectory) -> np.ndarray | None:
        """The segment's samples, or None past a position limit or too far off its leg."""
        qs = segment_samples(seg, self.radii[k], self.limits.a_max, self.step_m)
        slack = 1e-6  # as check_limits
        if np.any(qs < self.limits.q_lower - slack) or np.any(qs > self.limits.q_upper + slack):
            return None  # ruckig Community ignores position limits
        if deviation_m(qs, self.waypoints[k], self.waypoints[k + 1], self.radii[k]) > \
                self.max_deviation_m:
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
    """
    checked: list[tuple[Trajectory, ClearanceReport, int]] = []
    blended = plan_blended(waypoints, limits, checks=_Checks(
        waypoints, limits, checker, radii, step_m, max_deviation_m, checked))
    kept = [(rep, n) for seg in blended.trajectory.segments for s, rep, n in checked if s is seg]
    return blended, kept
