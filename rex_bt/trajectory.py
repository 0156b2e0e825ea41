"""A command's timed joint trajectory, sampled: where the arm is some seconds into a command.

Commands carry their trajectory (each `WorkPass` its recorded `TimedMotion`), so a ground can
drive the joints along it (a real arm: `control_msgs/FollowJointTrajectory`) and report where
they are (`JointState`); the supervisor's own record of the arm samples it the same way.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from rex_bt.interface import JointState, TimedMotion, WorkPass


def sample(motion: TimedMotion, t_s: float) -> np.ndarray:
    """The joints `t_s` [s] into a recorded motion, linearly between samples (held at its end).

    Args:
        motion: the recorded motion.
        t_s: time from the motion's start [s]; before 0 it is the start, past the end the end.

    Returns:
        The joint vector [rad, m].
    """
    times = np.asarray(motion.times_s)
    q = np.asarray(motion.q)
    return np.array([np.interp(t_s, times, q[:, j]) for j in range(q.shape[1])])


def then(first: TimedMotion, second: TimedMotion) -> TimedMotion:
    """One motion after the other, as one recorded motion (the second's tool).

    Args:
        first: the motion run first.
        second: the motion run after it.

    Returns:
        One `TimedMotion` lasting both durations.
    """
    times = (*first.times_s, *(first.duration_s + t for t in second.times_s))
    return TimedMotion(second.tool, first.duration_s + second.duration_s, times,
                       (*first.q, *second.q))


def pose_along(passes: Sequence[WorkPass], elapsed_s: float) -> np.ndarray | None:
    """The joints `elapsed_s` [s] into a command made of these passes (None: no trajectory).

    Each pass's motion places the tool, then the arm rests at its end while the tool cuts for
    the rest of the pass's duration.

    Args:
        passes: the command's passes, each with its `motion` (or none: then None).
        elapsed_s: time since the command started [s].

    Returns:
        The joint vector, or None when a pass carries no motion.
    """
    start = 0.0
    for work_pass in passes:
        if work_pass.motion is None:
            return None
        if elapsed_s < start + work_pass.duration_s:
            return sample(work_pass.motion, elapsed_s - start)
        start += work_pass.duration_s
    last = passes[-1].motion if passes else None
    return np.array(last.q[-1], dtype=float) if last is not None else None


def state_along(motion: TimedMotion, began_s: float, now_s: float) -> JointState:
    """The joint state at `now_s` of an arm driven along `motion` since `began_s`.

    Args:
        motion: the free move or command motion being followed.
        began_s: the ground's time the motion started [s].
        now_s: the ground's time now [s].

    Returns:
        The `JointState` at `now_s` (held at the motion's end once it is over).
    """
    return JointState(now_s, tuple(float(v) for v in sample(motion, now_s - began_s)))
