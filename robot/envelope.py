"""The arm's reach envelope: a sphere that holds every wrist point, IK's first, quick test.

A target whose wrist point (the cutting point less the tool's reach along its axis) lies outside
the sphere is out of reach for certain, so IK gives up on it without iterating.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin


@dataclass(frozen=True)
class ReachEnvelope:
    """A sphere about the shoulder's circle that contains every reachable wrist point [m]."""

    slew_centre_in_site: np.ndarray  # shoulder-height point on the slew axis
    max_radius_m: float  # bound on |wrist - slew_centre|, conservative

    def holds(self, position_in_site: np.ndarray, axis_in_site: np.ndarray,
              reach_m: float) -> bool:
        """Whether the wrist point of a target lies inside the sphere.

        On floats (IK asks on every solve): numpy's elementwise steps and a 3-term dot summed
        left to right, the same bits as norm(position - reach * axis - centre) in numpy.

        Args:
            position_in_site: the target cutting point [m].
            axis_in_site: the target working direction (unit).
            reach_m: the tool's reach from the wrist-yaw joint to its cutting point [m].

        Returns:
            False when the target is certainly out of reach.
        """
        px, py, pz = np.asarray(position_in_site, dtype=float).tolist()
        ax, ay, az = np.asarray(axis_in_site, dtype=float).tolist()
        cx, cy, cz = self.slew_centre_in_site.tolist()
        dx, dy, dz = px - reach_m * ax - cx, py - reach_m * ay - cy, pz - reach_m * az - cz
        return math.sqrt(dx * dx + dy * dy + dz * dz) <= self.max_radius_m


def reach_envelope(model: pin.Model, telescope_max_m: float) -> ReachEnvelope:
    """The sphere about the slew axis at shoulder height that holds every wrist point.

    Args:
        model: the arm's Pinocchio model (slew, boom, stick, telescope, wrist pitch, wrist yaw).
        telescope_max_m: the telescope's upper position limit [m].

    Returns:
        Its centre in the site frame [m] and a conservative radius: the sum of the links' lengths.
    """
    jp = model.jointPlacements
    slew_in_site = jp[1]
    shoulder_in_slew = jp[2].translation
    centre = slew_in_site.act(np.array([0.0, 0.0, shoulder_in_slew[2]]))
    radius = (
        np.hypot(shoulder_in_slew[0], shoulder_in_slew[1])
        + np.linalg.norm(jp[3].translation)
        + np.linalg.norm(jp[4].translation)
        + telescope_max_m
        + np.linalg.norm(jp[5].translation)
        + np.linalg.norm(jp[6].translation)
    )
    return ReachEnvelope(centre, float(radius))
