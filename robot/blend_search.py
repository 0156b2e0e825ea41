"""The search behind a blend: each via's velocity, tried quickest first, backing up where it fails.

`robot.blend.plan_blended` runs it. Per via, the heuristic velocity (`via_velocities`) at
two scales and a stop are timed by ruckig and ranked by this segment plus the next one to
rest; the first the caller's rules let through is kept. When every candidate fails, the via
before is stopped too and its segment redone.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple, Protocol

import numpy as np
from ruckig import InputParameter, Result, Ruckig, RuckigError, Synchronization, Trajectory

from robot.trajectory import JointLimits, JointTrajectory

# A via's heuristic velocity is tried at these multiples, and a stop, quickest first: the mean
# slope of a short rest-to-rest segment is well below the speed it could be passed at. 3x is
# chosen at 81 % of the realistic keyhole vias passed moving; 1x keeps corners and turning chains
# blended where 3x leaves the leg (session 10: the former 2x, 1.5x and 0.5x cost two ruckig
# problems each a via and moved a campaign's mean simulated time by under 0.5 %; docs/SPEED.md).
VIA_SCALES = (3.0, 1.0)
STATIONARY = 1e-4  # a joint moving less than this on either side of a via stops there [rad, m]
V_MARGIN = 0.999  # via velocities stay this share inside max_velocity (a valid ruckig target)

# accept(segment index, the ruckig segment) -> whether it keeps the caller's rules
SegmentCheck = Callable[[int, Trajectory], bool]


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
        self.zero_row = np.zeros(dof)  # the stop candidates' end velocity (never written to)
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
    ends: np.ndarray,
    rest: tuple[Trajectory, ...],
) -> list[tuple[Trajectory, np.ndarray]]:
    """Segment k from velocity v0 to each end velocity (rows of ends) and to rest, quickest first.

    Quickest counts this segment and the next one from its end to rest, so a via is not rushed
    into at a speed the arm then has to shed. From rest to rest it is the rest-to-rest segment.
    """
    found: list[tuple[float, int, Trajectory, np.ndarray]] = []
    v0_list = v0.tolist()
    starts_moving = any(v0_list)  # = v0.any(), on floats (numpy's any is slow)
    more = k + 2 < len(solver.rows)
    n_ends = len(ends)
    for i, v1_list in enumerate([*ends.tolist(), solver.zero]):
        v1 = ends[i] if i < n_ends else solver.zero_row
        ends_moving = i < n_ends and any(v1_list)  # the last, zero, is rest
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


class _Pending(NamedTuple):
    """A segment chosen before its costly check: where it went and what else was ranked."""

    k: int
    pos: int  # its index in the segment list
    ranked: list[tuple[Trajectory, np.ndarray]]
    rank: int  # its place in `ranked`
    samples: np.ndarray


_Ranked = list[tuple[Trajectory, np.ndarray]]  # segment candidates and their end velocities


class ViaSearch:
    """plan_blended's search: the segments so far, the vias' velocities, the pending checks.

    Args:
        wps: the waypoints (N, dof) [rad, m], N >= 3.
        rest: their rest-to-rest timing (the fallback, and the segments between two stops).
        limits: the joints' limits.
        accept: a moving segment's rules, asked of each candidate (None: every one passes).
        checks: instead of `accept`, the rules with the costly one checked for several.
    """

    def __init__(self, wps: np.ndarray, rest: JointTrajectory, limits: JointLimits,
                 accept: SegmentCheck | None, checks: SegmentChecks | None) -> None:
        self.wps, self.accept, self.checks = wps, accept, checks
        self.wanted = via_velocities(wps, np.diff(rest.times), limits)
        moving: list[bool] = np.asarray(self.wanted.any(axis=1)).tolist()
        self.stopped = [not m for m in moving]
        self.stopped[0] = self.stopped[-1] = True
        self.used = np.zeros_like(wps)  # the velocity each waypoint is passed with
        self.solver = _Solver(limits, wps)
        self.rest = rest.segments
        self.cap = V_MARGIN * limits.v_max
        self.low_cap = -self.cap
        self._scales = np.array(VIA_SCALES, dtype=float)[:, None]
        self._no_ends = np.zeros((0, wps.shape[1]))
        self.segments: list[Trajectory] = []
        self.pending: list[_Pending] = []

    def run(self) -> list[Trajectory]:
        """Choose segment after segment, backing up where a via has to stop.

        Returns:
            The chosen segments, one per pair of waypoints (`used` holds the vias' velocities).
        """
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
        # Every scale at once, (S, 1) x (dof,): each product is the one a scalar times the row
        # gives. np.minimum(np.maximum(...)) is np.clip's definition, without its dispatch.
        ends = self._no_ends if self.stopped[k + 1] else np.minimum(
            np.maximum(self._scales * self.wanted[k + 1], self.low_cap), self.cap)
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
        return refused.k, (refused.ranked, refused.rank + 1)
