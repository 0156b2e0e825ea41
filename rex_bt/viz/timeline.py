"""Simulated time -> animation time: motions play a few times faster, waits shrink to a beat.

A run spends most of its simulated time cutting and scanning with the arm still; played at one
rate the arm would blur or the file would be long. The map is piecewise linear and increasing,
and its knots go into the page so the panel can tell which step the animation is showing.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

MOTION_RATE = 3.0  # simulated seconds per animation second while the arm moves
WAIT_RATE = 120.0  # ... while it does not
MIN_WAIT_S = 0.25  # every wait shows for at least this long [animation s] (soil changes in it)
MAX_WAIT_S = 1.5
MAX_TOTAL_S = 240.0  # longer recordings are scaled down to this [animation s]


@dataclass(frozen=True)
class TimeMap:
    """Knots (simulated [s], animation [s]), both increasing; linear in between."""

    sim_s: tuple[float, ...]
    anim_s: tuple[float, ...]

    def __call__(self, t_s: float) -> float:
        """Animation time of simulated time `t_s` (clamped to the run)."""
        return float(np.interp(t_s, self.sim_s, self.anim_s))

    @property
    def duration_s(self) -> float:
        """Length of the animation [s]."""
        return self.anim_s[-1]

    @classmethod
    def build(cls, motions: Iterable[tuple[float, float]], end_s: float) -> TimeMap:
        """Map for motions given as (start, end) [simulated s] in a run ending at `end_s`."""
        spans: list[list[float]] = []
        for a, b in sorted(motions):
            if b <= a:
                continue
            if spans and a <= spans[-1][1]:
                spans[-1][1] = max(spans[-1][1], b)
            else:
                spans.append([a, b])
        sim, anim = [0.0], [0.0]

        def wait_until(t: float) -> None:
            gap = t - sim[-1]
            if gap > 1e-9:
                sim.append(t)
                anim.append(anim[-1] + min(MAX_WAIT_S, max(MIN_WAIT_S, gap / WAIT_RATE)))

        for a, b in spans:
            wait_until(a)
            sim.append(b)
            anim.append(anim[-1] + (b - max(a, sim[-2])) / MOTION_RATE)
        wait_until(max(end_s, sim[-1]))
        if len(sim) == 1:  # nothing happened: one beat of stillness
            sim.append(1.0)
            anim.append(MIN_WAIT_S)
        scale = min(1.0, MAX_TOTAL_S / anim[-1])
        return cls(tuple(sim), tuple(a * scale for a in anim))
