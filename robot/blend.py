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

    Args:
        waypoints: configurations (N, dof) [rad, m].
        durations_s: the rest-to-rest duration of each of the N - 1 segments [s].
        limits: the joints' limits; a via's speed stays V_MARGIN inside max velocity.

    Returns:
        (N, dof) velocities [/s], zero in the first and last rows.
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
    # np.minimum(np.maximum(...)) is np.clip's definition, without its dispatch
    v[1:-1] = np.minimum(np.maximum(np.where(moving, 0.5 * (before + after), 0.0), -cap), cap)
    return v


class _Solver:
    """One ruckig problem per call, with the limits and synchronisation of `plan_segments`.

    Made per plan: its waypoints are kept as lists (ruckig's inputs), and each via's look-ahead
    segments to rest by (via, velocity bytes): re-ranking a via asks for them again, and the
    stop candidate from the via is one of them (handed out, not shared).
    """

    def __init__(self, limits: JointLimits, wps: np.ndarray):
        dof = wps.shape[1]
        self.otg = Ruckig(dof)
        self.inp = InputParameter(dof)
        self.inp.max_velocity = limits.v_max.tolist()
        self.inp.max_acceleration = limits.a_max.tolist()
        self.inp.max_jerk = limits.j_max.tolist()
        # Phase where the end states allow a straight joint line (rest to rest), else ruckig falls
        # back to time synchronisation by itself.
        self.inp.synchronization = Synchronization.Phase
        self.zero = [0.0] * dof
        self.rows: list[list[float]] = wps.tolist()
        self._ahead: dict[tuple[int, bytes], Trajectory | None] = {}

    def ahead(self, k: int, v0: np.ndarray, v0_list: list[float]) -> Trajectory | None:
        """From waypoint k at velocity v0 to rest at k + 1 (kept: only its duration is read)."""
        key = (k, v0.tobytes())
        if key in self._ahead:
            return self._ahead[key]
        seg = self._ahead[key] = self.segment(k, v0_list, self.zero)
        return seg

    def to_rest(self, k: int, v0: np.ndarray, v0_list: list[float]) -> Trajectory | None:
        """The problem `ahead` solves, as a segment of the blend.

        A kept look-ahead is handed out once (dropped from the store): the blend tells its
        segments apart by identity.
        """
        key = (k, v0.tobytes())
        if key in self._ahead:
            return self._ahead.pop(key)
        return self.segment(k, v0_list, self.zero)

    def segment(self, k: int, v0: list[float], v1: list[float]) -> Trajectory | None:
        """From waypoint k at velocity v0 to k + 1 at v1, at rest in acceleration at both ends.

        Args:
            k: the segment's start waypoint.
            v0: start joint velocity [/s].
            v1: end joint velocity [/s].

        Returns:
            The ruckig trajectory, or None when ruckig cannot plan it.
        """
        inp = self.inp
        inp.current_position, inp.current_velocity = self.rows[k], v0
        inp.target_position, inp.target_velocity = self.rows[k + 1], v1
        inp.current_acceleration = inp.target_acceleration = self.zero
        traj = Trajectory(len(self.zero))
        try:
            result = self.otg.calculate(inp, traj)
        except RuckigError:  # an input it rejects outright is a segment it cannot plan
            return None
        return traj if result == Result.Working else None


def _ranked(
    solver: _Solver,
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
    v0_list = v0.tolist()
    starts_moving = any(v0_list)  # = v0.any(), on floats (numpy's any is slow)
    more = k + 2 < len(solver.rows)
    for i, v1 in enumerate([*ends, zero]):
        v1_list = v1.tolist()
        ends_moving = i < len(ends) and any(v1_list)  # the last, zero, is rest
        if not ends_moving:
            seg = solver.to_rest(k, v0, v0_list) if starts_moving else rest[k]
        else:
            seg = solver.segment(k, v0_list, v1_list)
        if seg is None:
            continue
        cost = float(seg.duration)
        if more and ends_moving:
            ahead = solver.ahead(k + 1, v1, v1_list)
            cost += float(ahead.duration) if ahead is not None else np.inf
        elif more:
            cost += float(rest[k + 1].duration)
        found.append((cost, i, seg, v1))
    found.sort(key=lambda c: (c[0], c[1]))
    return [(seg, v1) for _, _, seg, v1 in found]


class SegmentChecks(Protocol):
    """A caller's rules for moving segments, with the costly one checked for several at once."""

    def samples(self, k: int, seg: Trajectory) -> np.ndarray | None:
        """Segment k's configurations to check, or None when a cheap rule refuses it already.

        Args:
            k: the segment's index (from waypoint k to k + 1).
            seg: the ruckig segment.

        Returns:
            Its configurations (M, dof) to check, or None.
        """

    def clear(self, pending: list[tuple[int, Trajectory, np.ndarray]]) -> int:
        """How many of the segments, in order, keep the costly rule; each checked is recorded.

        Each segment's answer must be the one it gets alone (the first refused one decides).

        Args:
            pending: (index, ruckig segment, configurations from `samples`), in order.

        Returns:
            How many of them, from the first, keep the rule.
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
    search = _Search(wps, rest, limits, accept, checks)
    segments = search.run()
    blended = JointTrajectory(wps, segments)
    used = search.used
    n_blended = int(sum(bool(used[i].any()) for i in range(1, n - 1)))
    if n_blended == 0 or blended.duration_s >= rest.duration_s:
        return Blended(rest, n - 2, 0)
    return Blended(blended, n - 2, n_blended)


_Ranked = list[tuple[Trajectory, np.ndarray]]  # segment candidates and their end velocities


class _Search:
    """plan_blended's search: the segments so far, the vias' velocities, the pending checks."""

    def __init__(self, wps: np.ndarray, rest: JointTrajectory, limits: JointLimits,
                 accept: SegmentCheck | None, checks: SegmentChecks | None) -> None:
        self.wps, self.accept, self.checks = wps, accept, checks
        self.wanted = via_velocities(wps, np.diff(rest.times), limits)
        self.stopped = [not moving for moving in self.wanted.any(axis=1).tolist()]
        self.stopped[0] = self.stopped[-1] = True
        self.used = np.zeros_like(wps)  # the velocity each waypoint is passed with
        self.solver = _Solver(limits, wps)
        self.rest = rest.segments
        self.cap = V_MARGIN * limits.v_max
        self.low_cap = -self.cap
        self.segments: list[Trajectory] = []
        self.pending: list[_Pending] = []

    def run(self) -> list[Trajectory]:
        """Choose segment after segment, backing up where a via has to stop; the segments."""
        n = len(self.wps)
        resume: tuple[_Ranked, int] | None = None
        k = 0
        while k < n - 1 or self.pending:
            if k == n - 1:  # the end: what was taken on trust is checked now
                refused = self._refused_pending()
                if refused is None:
                    break
                k, resume = self._back_to(refused)
                continue
            if resume is not None:
                ranked, first = resume
                resume = None
            else:
                ranked, first = self._rank(k), 0
            chosen = self._choose(k, ranked, first)
            if chosen is None:  # even a stop at k + 1 fails: the speed through via k is the cause
                refused = self._refused_pending()  # a stop is decided on checked segments only
                if refused is not None:
                    k, resume = self._back_to(refused)
                    continue
                self.stopped[k] = True
                self.used[k] = 0.0
                self.segments.pop()
                k -= 1
                continue
            self.segments.append(chosen[0])
            self.used[k + 1] = chosen[1]
            k += 1
        return self.segments

    def _rank(self, k: int) -> _Ranked:
        """Segment k's candidates, the quickest first (`_ranked`)."""
        # np.minimum(np.maximum(...)) is np.clip's definition, without its dispatch
        ends = [] if self.stopped[k + 1] else [
            np.minimum(np.maximum(s * self.wanted[k + 1], self.low_cap), self.cap)
            for s in VIA_SCALES]
        return _ranked(self.solver, k, self.used[k], ends, self.rest)

    def _choose(self, k: int, ranked: _Ranked, first: int) -> tuple[Trajectory, np.ndarray] | None:
        """The first of ranked[first:] the rules let through (or take on trust), else None."""
        checks, accept = self.checks, self.accept
        for i in range(first, len(ranked)):
            seg, v1 = ranked[i]
            if seg is self.rest[k] or (checks is None and (accept is None or accept(k, seg))):
                return seg, v1
            if checks is not None:
                qs = checks.samples(k, seg)
                if qs is not None:
                    self.pending.append(_Pending(k, len(self.segments), ranked, i, qs))
                    return seg, v1
        return None

    def _refused_pending(self) -> _Pending | None:
        """Check the pending segments; the first refused one (the later ones are dropped)."""
        pending = self.pending
        if not pending or self.checks is None:
            return None
        kept = self.checks.clear([(p.k, self.segments[p.pos], p.samples) for p in pending])
        refused = pending[kept] if kept < len(pending) else None
        pending.clear()
        return refused

    def _back_to(self, refused: _Pending) -> tuple[int, tuple[_Ranked, int]]:
        """Drop the segments from the refused one on; where to go on: its k and next candidate."""
        del self.segments[refused.pos:]
        return refused.k, (refused.ranked, refused.index + 1)


def segment_samples(
    seg: Trajectory, radii: np.ndarray, a_max: np.ndarray, step_m: float
) -> np.ndarray:
    """Configurations along a ruckig segment (its start left out, its end included).

    No arm point moves more than step_m between two: over a coarse interval dt a joint moves at
    most dt * (mean of its end speeds + a_max * dt / 4) (its speed changes at most at a_max),
    times `radii` (per joint, how far an arm point can be from its axis; 1 for prismatic
    joints), and each interval is split to fit.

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
    edges = even_steps(0.0, duration, n).tolist()
    at_time = seg.at_time
    states = [at_time(t) for t in edges]  # (position, velocity, acceleration) at each edge
    speed = np.abs(np.array([state[1] for state in states], dtype=float))
    dt = duration / (n - 1)
    moved = dt * (0.5 * (speed[:-1] + speed[1:]) + 0.25 * a_max * dt)
    splits = np.maximum(1, np.ceil(moved @ radii / step_m)).astype(int)
    # The times as floats (even_floats is even_steps bit for bit): a few per coarse interval.
    # Each interval's last time is its end edge exactly, whose position is already known.
    # (One flat list of floats, reshaped: numpy converts it faster than a list of rows.)
    out: list[float] = []
    for i, m in enumerate(splits.tolist()):
        if m > 1:
            for t in even_floats(edges[i], edges[i + 1], m + 1)[1:-1]:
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
    dd = float(d @ d)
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

    def samples(self, k: int, seg: Trajectory) -> np.ndarray | None:
        """The segment's samples, or None past a position limit or too far off its leg."""
        qs = segment_samples(seg, self.radii[k], self.limits.a_max, self.step_m)
        if ((qs < self._q_low) | (qs > self._q_high)).any():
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
