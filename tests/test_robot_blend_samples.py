"""A moving segment's clearance samples: no arm point moves more than a step between two."""

from __future__ import annotations

import numpy as np
from ruckig import InputParameter, Result, Ruckig, Trajectory

from robot.blend import segment_samples


def _segment(rng: np.random.Generator, dof: int, limits: tuple[np.ndarray, ...],
             ) -> Trajectory:
    """A ruckig segment between random states, ends at rest or moving."""
    v_max, a_max, j_max = limits
    inp = InputParameter(dof)
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = (
        v_max.tolist(), a_max.tolist(), j_max.tolist())
    inp.current_position = rng.uniform(-1, 1, dof).tolist()
    inp.target_position = (np.array(inp.current_position)
                           + rng.uniform(-0.3, 0.3, dof) * rng.integers(0, 2, dof)).tolist()
    moving = rng.random() < 0.5
    inp.current_velocity = (rng.uniform(-0.5, 0.5, dof) * v_max * moving).tolist()
    inp.target_velocity = (rng.uniform(-0.5, 0.5, dof) * v_max * (rng.random() < 0.5)).tolist()
    traj = Trajectory(dof)
    assert Ruckig(dof).calculate(inp, traj) in (Result.Working, Result.Finished)
    return traj


def test_no_gap_between_samples_moves_an_arm_point_more_than_the_step() -> None:
    """The path between two samples (over joints, radius times travel) stays within the step.

    Segments end at rest or moving, and speed up and slow down inside a coarse interval.
    """
    rng = np.random.default_rng(4)
    dof = 3
    v_max = np.array([0.6, 0.4, 0.3])
    limits = (v_max, v_max * 1.0, v_max * 4.0)
    worst = 0.0
    for _ in range(60):
        seg = _segment(rng, dof, limits)
        if seg.duration <= 0.0:
            continue
        radii = rng.uniform(0.5, 6.0, dof)
        step_m = float(rng.uniform(0.005, 0.05))
        asked = _Asked(seg)
        qs = segment_samples(asked, radii, limits[1], step_m)
        times = sorted(set(asked.times) - {0.0})  # each sample's time, in order
        assert len(times) == len(qs)
        for t0, t1 in zip([0.0, *times[:-1]], times, strict=True):
            ts = np.linspace(t0, t1, 201)
            speed = np.abs(np.array([seg.at_time(t)[1] for t in ts])) @ radii
            path = float(np.sum((speed[1:] + speed[:-1]) / 2) * (t1 - t0) / 200)
            worst = max(worst, path / step_m)
    assert worst <= 1.0 + 1e-6, worst


class _Asked:
    """A segment that notes the times it is read at (each sample's time)."""

    def __init__(self, seg: Trajectory) -> None:
        self.seg, self.times = seg, list[float]()
        self.duration = seg.duration

    def at_time(self, t: float) -> object:
        self.times.append(t)
        return self.seg.at_time(t)
