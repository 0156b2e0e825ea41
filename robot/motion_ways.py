"""One tool target and the other ways to it: IK from a seed, a detour, tilted or slid variants.

`robot.motion` plans a whole path; this module holds what it asks about a single target: the
pose itself (`ToolTarget`), its IK answer from the last configuration, the detour an excavator
operator would make over the surface, and the tilted axes and slid points a local planner allows.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from robot.ik import ToolIk
from robot.model import RexArm

Vec3 = tuple[float, float, float]
SAFE_HEIGHT_M = 0.3  # detours carry the tool's cutting point this high above ground [m]
DETOUR_STEP_M = 0.15  # IK waypoint spacing along a detour's straight lines [m]
TILT_STEP_RAD = math.radians(1.0)  # tilted-axis retries go this far apart [rad]


@dataclass(frozen=True)
class ToolTarget:
    """Where the tool's cutting point goes (site frame [m]) and its working direction (unit)."""

    position_m: Vec3
    axis: Vec3
    axis_tolerance_rad: float = 0.0  # the axis may tilt this far if the exact one cannot plan
    slide_m: Vec3 = (0.0, 0.0, 0.0)  # and the point may move this far along x, y, z [m]


def ik_for(arm: RexArm) -> ToolIk:
    """Return the arm's IK solver (one per arm, kept on its context; deterministic).

    Args:
        arm: the arm model.

    Returns:
        The arm's `ToolIk`, made on first use.
    """
    return arm.context.made(ToolIk, lambda: ToolIk(arm))


def solve_target(
    arm: RexArm, tool: str, target: ToolTarget, q_seed: np.ndarray
) -> tuple[np.ndarray, str]:
    """IK for one target from `q_seed`: the answer and why it failed ('' when it converged).

    Args:
        arm: the arm model.
        tool: the mounted tool.
        target: the tool pose to reach.
        q_seed: the configuration IK starts from [rad, m].

    Returns:
        IK's configuration [rad, m], and '' or the reason it did not converge.
    """
    res = ik_for(arm).solve(tool, np.asarray(target.position_m), np.asarray(target.axis), q_seed)
    return res.q, ("" if res.converged else str(res.reason))


def bore_mouth(p: np.ndarray, axis: np.ndarray, z_safe: float) -> np.ndarray:
    """Where the line back along a tool's axis from p meets the ground (p itself if plumb/above).

    Args:
        p: a point of the tool's axis in the site frame [m].
        axis: the tool's working direction (unit).
        z_safe: the detour's safe height [m] (the line stops at ground or below it).

    Returns:
        The point where the tool's shank leaves the ground, or a copy of p.
    """
    if p[2] >= 0.0 or axis[2] > -0.5 or abs(axis[0]) + abs(axis[1]) < 1e-3:
        return p.copy()
    return np.asarray(p + axis * (min(0.0, z_safe) - p[2]) / axis[2])


def detour(
    arm: RexArm, tool: str, q_a: np.ndarray, target: ToolTarget, q_b: np.ndarray
) -> list[np.ndarray] | None:
    """IK waypoints lifting the tool from q_a to a safe height, across, and down to q_b.

    Args:
        arm: the arm model.
        tool: the mounted tool.
        q_a: the configuration the detour starts from [rad, m].
        target: the tool pose at its end.
        q_b: the target's IK answer [rad, m], the detour's last waypoint.

    Returns:
        The waypoints after q_a, each `DETOUR_STEP_M` or less apart, or None when IK fails on
        one of them.
    """
    p_a, axis_a = arm.tool_position(q_a, tool), arm.tool_axis(q_a, tool)
    p_b = np.asarray(target.position_m, dtype=float)
    axis_b = np.asarray(target.axis, dtype=float)
    z_safe = max(SAFE_HEIGHT_M, p_a[2], p_b[2])
    # A tool leaning off plumb leaves (and enters) the ground along its own axis, so its shank
    # stays in the bore it came down; a plumb one goes straight up, the same line.
    out_a, in_b = bore_mouth(p_a, axis_a, z_safe), bore_mouth(p_b, axis_b, z_safe)
    points: list[tuple[np.ndarray, np.ndarray]] = []
    for start, end, axis in (
        (p_a, out_a, axis_a),
        (out_a, np.array([out_a[0], out_a[1], z_safe]), axis_a),
        (np.array([out_a[0], out_a[1], z_safe]), np.array([in_b[0], in_b[1], z_safe]), axis_b),
        (np.array([in_b[0], in_b[1], z_safe]), in_b, axis_b),
        (in_b, p_b, axis_b),
    ):
        if np.linalg.norm(end - start) < 1e-9:
            continue
        n = max(1, int(np.ceil(np.linalg.norm(end - start) / DETOUR_STEP_M)))
        points += [(start + (end - start) * k / n, axis) for k in range(1, n + 1)]
    qs, q = [], q_a
    for p, axis in points[:-1]:
        step = ToolTarget((float(p[0]), float(p[1]), float(p[2])),
                          (float(axis[0]), float(axis[1]), float(axis[2])))
        q, why = solve_target(arm, tool, step, q)
        if why:
            return None
        qs.append(q)
    return [*qs, q_b]


def tilted_axes(arm: RexArm, target: ToolTarget) -> list[Vec3]:
    """Axes within the target's tolerance, smallest tilt first: in the arm plane, then across.

    Args:
        arm: the arm model (its slew axis gives the arm plane).
        target: the pose and its `axis_tolerance_rad`.

    Returns:
        Unit axes `TILT_STEP_RAD` apart in tilt, four per step (none for zero tolerance).
    """
    a = np.asarray(target.axis, dtype=float)
    a = a / np.linalg.norm(a)
    n = math.floor(target.axis_tolerance_rad / TILT_STEP_RAD + 1e-9)
    if n <= 0:
        return []
    slew = arm.model.jointPlacements[1].translation
    radial = np.asarray(target.position_m, dtype=float) - slew
    radial[2] = 0.0
    u = radial - (radial @ a) * a  # the arm plane's direction across the axis
    if np.linalg.norm(u) < 1e-6:
        u = np.cross(a, [0.0, 0.0, 1.0]) if abs(a[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
        u = u - (u @ a) * a
    u = u / np.linalg.norm(u)
    v = np.cross(a, u)
    out: list[Vec3] = []
    for k in range(1, n + 1):
        c, s = math.cos(k * TILT_STEP_RAD), math.sin(k * TILT_STEP_RAD)
        for d in (u, -u, v, -v):
            t = c * a + s * d
            out.append((float(t[0]), float(t[1]), float(t[2])))
    return out


def variants(arm: RexArm, target: ToolTarget) -> list[ToolTarget]:
    """The target's tilted axes within tolerance, then its slid points (the exact axis kept).

    Args:
        arm: the arm model.
        target: the pose, its axis tolerance and its slide per site axis [m].

    Returns:
        The targets to try, in order, after the exact one.
    """
    variants = [ToolTarget(target.position_m, axis) for axis in tilted_axes(arm, target)]
    for i, slack in enumerate(target.slide_m):
        for sign in (-1.0, 1.0) if slack > 0 else ():
            p = list(target.position_m)
            p[i] += sign * slack
            variants.append(ToolTarget((p[0], p[1], p[2]), target.axis))
    return variants

