"""Clearance samples along a straight joint-space leg: no arm point moves more than a step apart.

The bound is the joint motion weighted by how far an arm point can be from each joint's axis
(revolute joints: the tool point's distance plus the reach of the collision geometry beyond it;
prismatic joints: 1), so the spacing holds for every point of the arm, not just the tool.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pinocchio as pin

from robot.model import RexArm
from robot.spacing import even_steps

GEOMETRY_MARGIN_M = 0.5  # how far collision geometry reaches beyond the tool point [m]


def reach_radii(arm: RexArm, tool: str, qs: Sequence[np.ndarray]) -> np.ndarray:
    """Per joint: how far an arm point can be from that joint's axis [m] (1 for prismatic)."""
    revolute = arm.revolute_joints
    radii = np.where(arm.revolute, 0.0, 1.0)
    # max over the configurations, elementwise; every radius is > 0, so max(0, r) = r as before
    widest: np.ndarray | None = None
    for q in qs:
        r = _joint_radii(arm, tool, q, revolute)
        widest = r if widest is None else np.maximum(widest, r)
    if widest is not None:
        radii[revolute] = widest
    return radii


def _joint_radii(arm: RexArm, tool: str, q: np.ndarray, revolute: np.ndarray) -> np.ndarray:
    """Tool point's distance from each revolute joint at q, plus the geometry margin [m].

    Kept on the arm's context per (tool, q): a leg's end is the next leg's start.
    """
    key = (tool, np.asarray(q, dtype=float).tobytes())
    cached = arm.context.joint_radii.get(key)
    if cached is not None:
        return cached
    pin.forwardKinematics(arm.model, arm.data, q)
    tip = pin.updateFramePlacement(arm.model, arm.data, arm.tcp_frame(tool)).translation
    joints_in_site = arm.data.oMi
    out = []
    for j in revolute.tolist():
        v = tip - joints_in_site[j + 1].translation
        out.append(math.sqrt(v.dot(v)) + GEOMETRY_MARGIN_M)  # = np.linalg.norm(v), cheaper
    return arm.context.joint_radii.put(key, np.array(out))


def leg_samples(
    arm: RexArm, tool: str, q_a: np.ndarray, q_b: np.ndarray, step_m: float
) -> np.ndarray:
    """Return configurations along q_a -> q_b; no arm point moves more than step_m between two."""
    bound_m = float(np.abs(q_b - q_a) @ reach_radii(arm, tool, (q_a, q_b)))
    n = max(1, int(np.ceil(bound_m / step_m)))
    s = even_steps(0.0, 1.0, n + 1)[:, None]
    return np.asarray(q_a + s * (q_b - q_a))
