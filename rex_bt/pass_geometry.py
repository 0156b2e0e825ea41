"""The machine's pass geometry and timing: slices of a plunge, neighbours, the traverse."""

from __future__ import annotations

import numpy as np

from rex_bt.interface import HEADING_AXIS, Heading
from rex_bt.world.geometry import Cuboid
from robot.clearance import Box
from robot.trajectory import JointTrajectory


def traverse_s(trajectory: JointTrajectory, n_targets: int) -> float:
    """How long a pass's motion runs from its first target to its end [s], at most.

    Each target adds at least one waypoint after the ones before it (a detour adds more), so
    the first target is reached no later than the waypoint `n_targets` from the end.
    """
    first = len(trajectory.waypoints) - n_targets
    return float(trajectory.duration_s - trajectory.times[max(first, 0)])


def touching(a: Box, b: Box, eps_m: float = 1e-6) -> bool:
    """Whether two boxes overlap or meet (share a face, an edge or a corner)."""
    return all(a.lo[i] <= b.hi[i] + eps_m and b.lo[i] <= a.hi[i] + eps_m for i in range(3))


def slices(volume: Cuboid, heading: Heading, depth_m: float) -> list[Cuboid]:
    """`volume` cut across `heading` into slices `depth_m` thick, in the order the face advances."""
    axis = HEADING_AXIS[heading]  # a horizontal heading: a plunge slices across x or y
    lo, hi = volume.lo[axis], volume.hi[axis]
    n = max(1, int(np.ceil((hi - lo) / depth_m - 1e-9)))
    edges = np.linspace(lo, hi, n + 1)
    cuts = [volume.with_face(axis, 0, float(edges[k])).with_face(axis, 1, float(edges[k + 1]))
            for k in range(n)]
    return cuts if heading.startswith("+") else cuts[::-1]
