"""Jerk-limited joint trajectories: one ruckig calculate() per segment, chained rest-to-rest.

Ruckig Community computes waypoint problems only via its cloud API, so each pair of waypoints is
its own offline problem. With phase synchronisation and rest at both ends, every joint follows
the same normalised profile, so a segment's joint path is the straight line between its
waypoints: clearance can be checked along that line, and the position limits hold between two
in-limit waypoints (ruckig ignores min/max_position; `check_limits` samples to prove it).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from itertools import accumulate

import numpy as np
from ruckig import InputParameter, Result, Ruckig, Synchronization, Trajectory

from robot.errors import RobotError
from robot.spacing import even_steps


class TrajectoryError(RobotError):
    """Ruckig refused a segment (the message carries its result code and the waypoints)."""


@dataclass(frozen=True)
class JointLimits:
    """Per-joint bounds: position [rad or m], velocity [/s], acceleration [/s^2], jerk [/s^3]."""

    q_lower: np.ndarray
    q_upper: np.ndarray
    v_max: np.ndarray
    a_max: np.ndarray
    j_max: np.ndarray

    def __getstate__(self) -> dict[str, object]:
        """The five limits, without the ruckig solver kept on them (`plan_segments`)."""
        return {k: v for k, v in self.__dict__.items() if k != "_rest_to_rest"}


class JointTrajectory:
    """Ruckig segments through `waypoints`; `times[i]` is when waypoint i is reached [s].

    `plan_segments` makes them rest to rest; `robot.blend` passes some waypoints moving.
    """

    def __init__(self, waypoints: np.ndarray, segments: Sequence[Trajectory],
                 at_rest_with: JointLimits | None = None):
        self.waypoints = np.asarray(waypoints, dtype=float)
        self._segments = list(segments)
        # the limits `plan_segments` timed it with, rest to rest (None: anything else)
        self.at_rest_with = at_rest_with
        # = np.concatenate([[0.0], np.cumsum(durations)]): cumsum adds in turn, as floats do
        times = [0.0, *accumulate(s.duration for s in self._segments)]
        self.times: np.ndarray = np.array(times)
        self.duration_s: float = times[-1]

    @property
    def segments(self) -> tuple[Trajectory, ...]:
        """The ruckig segments, one per pair of consecutive waypoints."""
        return tuple(self._segments)

    def _locate(self, t_s: float) -> tuple[int, float]:
        t = min(max(t_s, 0.0), self.duration_s)
        i = int(np.searchsorted(self.times, t, side="right")) - 1
        i = min(max(i, 0), len(self._segments) - 1)
        return i, t - float(self.times[i])

    def sample(self, t_s: float) -> np.ndarray:
        """Joint positions at time t_s (clamped to [0, duration]).

        Args:
            t_s: the time [s].

        Returns:
            The joint positions, shape (dof,) [rad, m].
        """
        if not self._segments:
            return self.waypoints[0].copy()
        i, tau = self._locate(t_s)
        return np.asarray(self._segments[i].at_time(tau)[0])

    def sample_state(self, t_s: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Position, velocity and acceleration at time t_s.

        Args:
            t_s: the time [s] (clamped to [0, duration]).

        Returns:
            Position [rad, m], velocity [/s] and acceleration [/s^2], each shape (dof,).
        """
        if not self._segments:
            zero = np.zeros_like(self.waypoints[0])
            return self.waypoints[0].copy(), zero, zero.copy()
        i, tau = self._locate(t_s)
        p, v, a = self._segments[i].at_time(tau)
        return np.asarray(p), np.asarray(v), np.asarray(a)

    def sample_states(self, times_s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Positions, velocities and accelerations (each (N, dof)) at many times (clamped).

        Args:
            times_s: the times [s], shape (N,).

        Returns:
            Positions, velocities and accelerations, each shape (N, dof).
        """
        states = self.sample_states_stacked(times_s)
        return states[:, 0], states[:, 1], states[:, 2]

    def sample_states_stacked(self, times_s: np.ndarray) -> np.ndarray:
        """`sample_states` as one (N, 3, dof) array: position, velocity, acceleration.

        Args:
            times_s: the times [s], shape (N,) (clamped to [0, duration]).

        Returns:
            Shape (N, 3, dof): position, velocity, acceleration at each time.
        """
        times = np.asarray(times_s, dtype=float)
        if not self._segments:
            p = np.repeat(self.waypoints[None, :1], len(times), axis=0)
            return np.concatenate([p, np.zeros_like(p), np.zeros_like(p)], axis=1)
        seg, tau = self._located(times)
        segments = self._segments
        if not tau:
            return np.array([], dtype=float)
        # One flat list of floats, reshaped: numpy converts it faster than nested lists.
        flat: list[float] = []
        for i, x in zip(seg, tau, strict=True):
            p, v, a = segments[i].at_time(x)
            flat += p
            flat += v
            flat += a
        return np.array(flat, dtype=float).reshape(len(tau), 3, -1)

    def sample_positions(self, times_s: np.ndarray) -> list[list[float]]:
        """`sample_states`' positions as lists of floats (the same floats), nothing else read.

        Args:
            times_s: the times [s], shape (N,) (clamped to [0, duration]).

        Returns:
            N lists of dof joint positions [rad, m].
        """
        times = np.asarray(times_s, dtype=float)
        if not self._segments:
            return [self.waypoints[0].tolist() for _ in range(len(times))]
        seg, tau = self._located(times)
        segments = self._segments
        return [segments[i].at_time(x)[0] for i, x in zip(seg, tau, strict=True)]

    def _located(self, times: np.ndarray) -> tuple[list[int], list[float]]:
        """Each time's segment and the time into it, the times clamped to [0, duration]."""
        t = np.minimum(np.maximum(times, 0.0), self.duration_s)
        seg = np.searchsorted(self.times, t, side="right") - 1
        seg = np.minimum(np.maximum(seg, 0), len(self._segments) - 1)  # = np.clip, cheaper
        return seg.tolist(), (t - self.times[seg]).tolist()

    def time_at_fraction(self, segment: int, s: float) -> float:
        """Return the time [s] at which `segment` has covered fraction s of its straight path.

        Args:
            segment: the segment's index (a rest-to-rest one: its path is the straight line).
            s: the fraction of the line, 0 to 1.

        Returns:
            The time from the trajectory's start [s], to bisection's 40 halvings.
        """
        seg = self._segments[segment]
        q0, q1 = self.waypoints[segment], self.waypoints[segment + 1]
        j = int(np.argmax(np.abs(q1 - q0)))
        if abs(q1[j] - q0[j]) < 1e-12:
            return float(self.times[segment])
        lo, hi = 0.0, seg.duration
        for _ in range(40):  # bisection: the profile is monotone along a rest-to-rest line
            mid = 0.5 * (lo + hi)
            frac = (seg.at_time(mid)[0][j] - q0[j]) / (q1[j] - q0[j])
            lo, hi = (mid, hi) if frac < s else (lo, mid)
        return float(self.times[segment] + 0.5 * (lo + hi))


def plan_segments(waypoints: np.ndarray, limits: JointLimits) -> JointTrajectory:
    """Time a sequence of configurations rest-to-rest, jerk-limited, phase-synchronised.

    Args:
        waypoints: the configurations, shape (K, dof) [rad, m].
        limits: the joints' velocity, acceleration and jerk limits.

    Returns:
        One ruckig segment per pair of consecutive waypoints, at rest at each.

    Raises:
        TrajectoryError: ruckig refused a segment.
    """
    wps = np.asarray(waypoints, dtype=float)
    dof = wps.shape[1]
    otg, inp = _rest_to_rest(limits, dof)
    zero = [0.0] * dof
    segments: list[Trajectory] = []
    for k in range(len(wps) - 1):
        inp.current_position = wps[k].tolist()
        inp.target_position = wps[k + 1].tolist()
        inp.current_velocity = inp.current_acceleration = zero
        inp.target_velocity = inp.target_acceleration = zero
        traj = Trajectory(dof)
        result = otg.calculate(inp, traj)
        if result != Result.Working:
            raise TrajectoryError(
                f"ruckig returned {result} for segment {k}: "
                f"{wps[k].round(4).tolist()} -> {wps[k + 1].round(4).tolist()}"
            )
        segments.append(traj)
    return JointTrajectory(wps, segments, limits)


def _rest_to_rest(limits: JointLimits, dof: int) -> tuple[Ruckig, InputParameter]:
    """A ruckig solver and its input with these limits, phase-synchronised; kept on `limits`.

    `calculate` reads only its input, so one pair serves every segment timed with the same
    limits (an arm's `limits_of` is one record per arm, so one run's); each call sets the ends.
    """
    kept = limits.__dict__.get("_rest_to_rest")
    if kept is None or kept[1].degrees_of_freedom != dof:
        inp = InputParameter(dof)
        inp.max_velocity = limits.v_max.tolist()
        inp.max_acceleration = limits.a_max.tolist()
        inp.max_jerk = limits.j_max.tolist()
        inp.synchronization = Synchronization.Phase
        kept = (Ruckig(dof), inp)
        object.__setattr__(limits, "_rest_to_rest", kept)  # a cache, not a field: frozen stays
    return kept


@dataclass(frozen=True)
class LimitViolation:
    """The first sampled limit breach: which joint, which quantity, when."""

    joint: int
    quantity: str  # "position", "velocity", "acceleration"
    t_s: float
    value: float
    bound: float


def check_limits(
    traj: JointTrajectory, limits: JointLimits, dt_s: float = 0.02, slack: float = 1e-6
) -> LimitViolation | None:
    """Sample the trajectory every dt_s and return the first limit it breaks, if any.

    "First" is the earliest sample; within it position, then velocity, then acceleration,
    then the lowest joint index.

    Args:
        traj: the trajectory.
        limits: the bounds of position, velocity and acceleration.
        dt_s: the sampling step [s] (both ends are always sampled).
        slack: how far beyond a bound still counts as within it.

    Returns:
        The first breach, or None when every sample keeps every limit.
    """
    n = max(2, int(np.ceil(traj.duration_s / dt_s)) + 1)
    times = even_steps(0.0, traj.duration_s, n)
    states = traj.sample_states_stacked(times)  # (N, 3, dof): position, velocity, acceleration
    lo, hi = _bounds(limits)
    # One comparison over all three quantities (the same floats as three), then the first row.
    bad = (states < lo - slack) | (states > hi + slack)
    rows = np.nonzero(bad.reshape(len(states), -1).any(axis=1))[0]
    if rows.size == 0:
        return None
    k = int(rows[0])
    quantity, j = divmod(int(np.flatnonzero(bad[k])[0]), states.shape[2])  # row-major: q, v, a
    value = float(states[k, quantity, j])
    bound = float(lo[quantity, j] if value < lo[quantity, j] else hi[quantity, j])
    return LimitViolation(j, _QUANTITIES[quantity], float(times[k]), value, bound)


def check_limits_at_rest(
    traj: JointTrajectory, limits: JointLimits, dt_s: float = 0.02, slack: float = 1e-6
) -> LimitViolation | None:
    """`check_limits` for a `plan_segments` trajectory timed with `limits`, from its waypoints.

    Conservative by proof, not by sampling: a phase-synchronised rest-to-rest segment moves
    every joint along the straight line between its waypoints with one normalised profile s(t),
    the limiting joint's time-optimal one from rest to rest, which does not reverse, so
    0 <= s <= 1 and each position lies between the segment's two ends; ruckig keeps velocity
    and acceleration within the limits it was given. So when every waypoint is within the
    position limits, no sample can breach one (the premise of the straight legs' clearance
    check too; the evidence in docs/ARCHITECTURE.md). Any other trajectory (blended, or timed
    with other velocity or acceleration limits) and any waypoint out of limits: sampled.

    Args:
        traj: the trajectory; `plan_segments(waypoints, limits)`'s is checked at its waypoints.
        limits: the limits to keep.
        dt_s: the sampling step of the check when a waypoint is out of limits [s].
        slack: how far beyond a bound still counts as within it.

    Returns:
        None for a rest-to-rest trajectory whose waypoints keep their position limits, else
        `check_limits`' answer.
    """
    timed = traj.at_rest_with
    wps = traj.waypoints
    if (timed is not None and _same(timed.v_max, limits.v_max) and _same(timed.a_max, limits.a_max)
            and bool(((wps >= limits.q_lower - slack) & (wps <= limits.q_upper + slack)).all())):
        return None
    return check_limits(traj, limits, dt_s, slack)


def _same(a: np.ndarray, b: np.ndarray) -> bool:
    """The same limits (most often the arm's own array: no comparison)."""
    return a is b or np.array_equal(a, b)


_QUANTITIES = ("position", "velocity", "acceleration")


def _bounds(limits: JointLimits) -> tuple[np.ndarray, np.ndarray]:
    """(3, dof) lower and upper bounds of position, velocity and acceleration."""
    lo = np.stack([limits.q_lower, -limits.v_max, -limits.a_max])
    hi = np.stack([limits.q_upper, limits.v_max, limits.a_max])
    return lo, hi
