"""Clearance samples along a straight joint-space leg: no arm point moves more than a step apart.

The bound is the joint motion weighted by how far an arm point can be from each joint's axis
(revolute joints: the tool point's distance plus the reach of the collision geometry beyond it;
prismatic joints: 1), so the spacing holds for every point of the arm, not just the tool.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from functools import lru_cache

import numpy as np
import pinocchio as pin

from robot.model import RexArm
from robot.spacing import even_steps

GEOMETRY_MARGIN_M = 0.5  # how far collision geometry reaches beyond the tool point [m]


def reach_radii(arm: RexArm, tool: str, qs: Sequence[np.ndarray]) -> np.ndarray:
    """Per joint: how far an arm point can be from that joint's axis [m] (1 for prismatic).

    Args:
        arm: the arm model.
        tool: the mounted tool.
        qs: the configurations the bound must hold at (a leg's two ends) [rad, m].

    Returns:
        Per joint, the largest radius over `qs`, shape (nq,) (no `qs`: 0 for revolute joints).
    """
    # max over the configurations, elementwise (the prismatic joints' 1 is every q's)
    widest: np.ndarray | None = None
    for q in qs:
        r = _joint_radii(arm, tool, q)
        widest = r if widest is None else np.maximum(widest, r)
    return np.where(arm.revolute, 0.0, 1.0) if widest is None else widest


def _joint_radii(arm: RexArm, tool: str, q: np.ndarray) -> np.ndarray:
    """Per joint at q: tool point to revolute joint plus the geometry margin [m]; 1 if prismatic.

    Kept on the arm's context per (tool, q): a leg's end is the next leg's start.
    """
    key = (tool, np.asarray(q, dtype=float).tobytes())
    cached = arm.context.joint_radii.get(key)
    if cached is not None:
        return cached
    pin.forwardKinematics(arm.model, arm.data, q)
    tip = pin.updateFramePlacement(arm.model, arm.data, arm.tcp_frame(tool)).translation
    tx, ty, tz = tip.tolist()  # floats: arithmetic on numpy scalars costs a microsecond each
    joints_in_site = arm.data.oMi.tolist()  # one call (indexing oMi wraps each item anew)
    out = [1.0] * arm.model.nq  # prismatic joints: 1
    for j in arm.revolute_joints.tolist():
        jx, jy, jz = joints_in_site[j + 1].translation.tolist()
        dx, dy, dz = tx - jx, ty - jy, tz - jz
        # = np.linalg.norm(tip - joint): numpy's 3-term dot sums left to right, on floats
        out[j] = math.sqrt(dx * dx + dy * dy + dz * dz) + GEOMETRY_MARGIN_M
    radii = np.array(out)
    radii.flags.writeable = False  # shared by every leg that ends at q
    return arm.context.joint_radii.put(key, radii)


@lru_cache(maxsize=256)
def _fractions(n: int) -> np.ndarray:
    """even_steps(0, 1, n + 1) as a read-only column: a leg of n steps (kept per n)."""
    s = even_steps(0.0, 1.0, n + 1)[:, None]
    s.flags.writeable = False
    return s


def leg_samples(
    arm: RexArm, tool: str, q_a: np.ndarray, q_b: np.ndarray, step_m: float
) -> np.ndarray:
    """Return configurations along q_a -> q_b; no arm point moves more than step_m between two.

    Args:
        arm: the arm model.
        tool: the mounted tool.
        q_a: the leg's start [rad, m].
        q_b: the leg's end [rad, m].
        step_m: the largest displacement of any arm point between two samples [m].

    Returns:
        Shape (n + 1, nq): q_a, then n >= 1 even steps to q_b (to rounding).
    """
    bound_m = float(np.abs(q_b - q_a) @ reach_radii(arm, tool, (q_a, q_b)))
    n = max(1, int(np.ceil(bound_m / step_m)))
    return np.asarray(q_a + _fractions(n) * (q_b - q_a))
