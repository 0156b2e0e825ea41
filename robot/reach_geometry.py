"""Closed-form reachability of a tool position + axis for this arm's chain, for many targets.

The chain is slew (z), boom (-y), stick fold (y), telescope (x), wrist pitch (y), wrist yaw (z),
tool roll (x), with the tool's cutting point on the roll axis. The tool axis fixes the wrist-yaw
joint W = p - reach * a; W fixes the slew plane (two ways: facing it or reaching back); the axis's
component across the plane fixes the wrist yaw (two ways) and with it the wrist-pitch link's
direction, so the wrist-pitch joint P. What is left is planar: boom B and stick l (the telescope
makes l a range) reaching P with the stick folded down, the fold, boom and wrist-pitch angles
in their limits. Each limit is crossed at a root of a quadratic in l, so testing every root and
every midpoint between consecutive roots decides the planar question exactly.

A reached target comes with a configuration whose forward kinematics the caller checks; an
unreached one is only claimed with every limit widened by a margin well above the IK's
tolerance, so the IK could not converge there either. The rest (the thin shell between, and the
degenerate wrists on the slew axis or across the plane) are left to the IK.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum

import numpy as np

from robot.ik import AXIS_TOL_RAD, POSITION_TOL_M
from robot.model import RexArm

# Margins of the "certainly out of reach" test. The IK's tolerances (0.5 mm, 1 mrad) let it
# accept a target up to ~2.3 mm of wrist motion (1 mrad over the longest tool) from one it can
# meet exactly. The slew and the wrist yaw, which follow from the wrist and the axis alone, are
# widened by three times the turn that motion bounds (large for the slew when the wrist is near
# its axis, for the yaw when the tool axis is nearly across the slew plane); the planar joints
# by a fixed margin besides, for the boom-stick triangle's own sensitivity.
WIDEN_RAD = 0.05  # joint angle limits widened by this [rad], besides the lever terms
WIDEN_M = 0.02  # telescope range and the boom-stick triangle widened by this [m], besides
LEVER_SAFETY = 3.0  # the lever terms, in units of what the IK's tolerance can move a joint
DEGENERATE_M = 0.05  # wrist this close to the slew axis [m], or |cos wrist yaw| this small
_CHAIN = ("JointModelRZ", "JointModelRevoluteUnaligned", "JointModelRY", "JointModelPX",
          "JointModelRY", "JointModelRZ", "JointModelRX")


class Reach(IntEnum):
    """What the closed form decided about one target."""

    MISSED = -1  # out of reach even with every limit widened
    UNDECIDED = 0  # near the boundary or degenerate: ask the IK
    REACHED = 1  # a configuration within the limits meets it (checked by forward kinematics)


@dataclass(frozen=True)
class ArmChain:
    """The lengths [m] and limits of the chain, read from the model."""

    shoulder_x_m: float  # boom pivot from the slew axis, in the turret frame
    shoulder_z_m: float
    boom_m: float  # boom pivot to stick pivot
    stick_fixed_m: float  # stick pivot to wrist pitch at zero telescope extension
    wrist_m: float  # wrist pitch to wrist yaw
    q_lower: np.ndarray
    q_upper: np.ndarray

    @classmethod
    def of_arm(cls, arm: RexArm) -> ArmChain | None:
        """The chain of `arm`, or None when its joints are not this shape (then use the IK).

        Args:
            arm: the arm model.

        Returns:
            The chain's lengths and a copy of the joint limits, or None.
        """
        model = arm.model
        if model.njoints != 8 or model.nq != 7:
            return None
        if tuple(model.joints[i].shortname() for i in range(1, 8)) != _CHAIN:
            return None
        if not np.allclose(model.joints[2].extract().axis, (0.0, -1.0, 0.0)):
            return None
        jp = model.jointPlacements
        offsets = [np.asarray(jp[i].translation, dtype=float) for i in range(2, 8)]
        straight = all(np.array_equal(jp[i].rotation, np.eye(3)) for i in range(2, 8))
        if not straight or any(o[1] != 0.0 for o in offsets) or any(
                o[2] != 0.0 for o in offsets[1:]):
            return None
        return cls(float(offsets[0][0]), float(offsets[0][2]), float(offsets[1][0]),
                   float(offsets[2][0] + offsets[3][0]), float(offsets[4][0]),
                   arm.q_lower.copy(), arm.q_upper.copy())


def tool_is_on_roll_axis(arm: RexArm, tool: str) -> bool:
    """True when the tool's cutting point lies on the roll axis with its axis along it.

    Args:
        arm: the arm model.
        tool: the tool.

    Returns:
        Whether the closed form applies to `tool`.

    Raises:
        UnknownTool: `tool` is not a registered tool.
    """
    frame = arm.model.frames[arm.tcp_frame(tool)]
    t, r = frame.placement.translation, frame.placement.rotation
    return (frame.parentJoint == 7 and t[1] == 0.0 and t[2] == 0.0 and t[0] > 0.0
            and bool(np.allclose(r[:, 2], (1.0, 0.0, 0.0))))


def _wrap(angle: np.ndarray) -> np.ndarray:
    return (angle + np.pi) % (2.0 * np.pi) - np.pi


def _within(v: np.ndarray, lo: float, hi: float, widen: float | np.ndarray) -> np.ndarray:
    return (v >= lo - widen) & (v <= hi + widen)


def _quadratic_roots(b_half: np.ndarray, c: np.ndarray) -> list[np.ndarray]:
    """Roots of l^2 - 2 b_half l + c (NaN where none)."""
    disc = b_half * b_half - c
    root = np.sqrt(np.where(disc >= 0.0, disc, np.nan))
    return [b_half - root, b_half + root]


def _planar(chain: ArmChain, r: np.ndarray, h: np.ndarray, phi: np.ndarray, widen_rad: float,
            widen_pitch: np.ndarray, widen_m: np.ndarray, move_m: np.ndarray,
            ) -> tuple[np.ndarray, np.ndarray]:
    """Boom, fold, telescope and wrist pitch reaching (r, h) from the shoulder, pitch link at phi.

    Limits are widened per target (N,): the wrist pitch by `widen_pitch`, lengths by `widen_m`,
    boom and fold by `widen_rad` plus the turn of the line to (r, h) when it moves `move_m`.
    Returns (found (N,), q[1:5] (N, 4)); q is meaningful where found.
    """
    lo, hi, boom = chain.q_lower, chain.q_upper, chain.boom_m
    dist = np.hypot(r, h)
    psi = np.arctan2(h, r)
    widen_arm = widen_rad + move_m / np.maximum(dist, DEGENERATE_M)
    l_lo = chain.stick_fixed_m + lo[3] - widen_m
    l_hi = chain.stick_fixed_m + hi[3] + widen_m
    b2d2 = boom * boom - dist * dist
    cands = [l_lo, l_hi, np.abs(dist - boom), dist + boom]
    for lim in (lo[1] - widen_arm, hi[1] + widen_arm):  # boom: l^2 = B^2 + D^2 - 2BD cos(q1-psi)
        cands.append(np.sqrt(np.maximum(boom * boom + dist * dist
                                        - 2.0 * boom * dist * np.cos(lim - psi), 0.0)))
    for lim in (lo[2] - widen_arm, hi[2] + widen_arm):  # fold: cos(pi - q2) = (B^2+l^2-D^2)/2Bl
        cands += _quadratic_roots(boom * np.cos(np.pi - lim), b2d2)
    for lim in (lo[4] - widen_pitch, hi[4] + widen_pitch):  # pitch: cos(psi-phi-q4) = (..)/2Dl
        cands += _quadratic_roots(dist * np.cos(psi - phi - lim), -b2d2)
    knots = np.stack(cands, axis=1)
    l_lo_, l_hi_ = l_lo[:, None], l_hi[:, None]
    knots = np.sort(np.clip(np.where(np.isnan(knots), l_lo_, knots), l_lo_, l_hi_), axis=1)
    # Midpoints first: a configuration strictly inside a feasible interval is the one kept.
    ell = np.concatenate([(knots[:, 1:] + knots[:, :-1]) / 2.0, knots], axis=1)
    d, w_m = dist[:, None], widen_m[:, None]
    w_arm, w_pitch = widen_arm[:, None], widen_pitch[:, None]
    ok = (ell >= np.abs(d - boom) - w_m) & (ell <= d + boom + w_m)
    cos_gamma = np.clip((boom * boom + ell * ell - d * d) / (2.0 * boom * ell), -1.0, 1.0)
    cos_alpha = np.clip((boom * boom + d * d - ell * ell) / (2.0 * boom * np.maximum(d, 1e-12)),
                        -1.0, 1.0)
    q2 = np.pi - np.arccos(cos_gamma)
    q1 = _wrap(psi[:, None] + np.arccos(cos_alpha))
    q4 = _wrap(q1 - q2 - phi[:, None])
    ok &= _within(q1, lo[1], hi[1], w_arm) & _within(q2, lo[2], hi[2], w_arm)
    ok &= _within(q4, lo[4], hi[4], w_pitch)
    pick = np.argmax(ok, axis=1)
    rows = np.arange(len(r))
    q = np.stack([q1[rows, pick], q2[rows, pick], ell[rows, pick] - chain.stick_fixed_m,
                  q4[rows, pick]], axis=1)
    return ok.any(axis=1), q


def _solve(chain: ArmChain, wrist_in_slew: np.ndarray, axis_in_slew: np.ndarray,
           widen_rad: float, widen_m: float, slack_m: float = 0.0,
           ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Try the four (slew plane x wrist yaw) branches; (found, q (N, 7), degenerate).

    Every limit is widened by `widen_rad` or `widen_m`, and by what moving the wrist `slack_m`
    (how far the IK may leave it from an exact solution) could turn or move that joint, times
    LEVER_SAFETY. Each branch only looks at the targets the ones before it left.
    """
    n = len(wrist_in_slew)
    lo, hi = chain.q_lower, chain.q_upper
    found = np.zeros(n, dtype=bool)
    q_out = np.zeros((n, 7))
    horizontal = np.hypot(wrist_in_slew[:, 0], wrist_in_slew[:, 1])
    degenerate = horizontal < DEGENERATE_M
    theta0 = np.arctan2(wrist_in_slew[:, 1], wrist_in_slew[:, 0])
    # The slew turns by (wrist motion) / (its lever); the axis then turns by that plus the IK's
    # axis tolerance, which the wrist yaw and the pitch link's direction see over |cos yaw|.
    turn = LEVER_SAFETY * slack_m / np.maximum(horizontal, DEGENERATE_M)
    tilt = turn + (LEVER_SAFETY * AXIS_TOL_RAD if slack_m > 0.0 else 0.0)
    for facing in (1.0, -1.0):
        theta = theta0 if facing > 0 else _wrap(theta0 + np.pi)
        c, s = np.cos(theta), np.sin(theta)
        ay = -s * axis_in_slew[:, 0] + c * axis_in_slew[:, 1]
        across = np.sqrt(np.maximum(1.0 - ay * ay, 0.0))  # |cos wrist yaw|
        degenerate |= across < DEGENERATE_M
        w_rad = widen_rad + tilt / np.maximum(across, DEGENERATE_M)
        # The wrist pitch joint moves with the wrist and by its 0.12 m lever as the link turns.
        move = LEVER_SAFETY * slack_m + chain.wrist_m * (w_rad - widen_rad)
        w_m = widen_m + move
        for sign in (1.0, -1.0):
            yaw = np.arcsin(np.clip(ay, -1.0, 1.0))
            yaw = yaw if sign > 0 else _wrap(np.pi - yaw)
            # The slew and the wrist yaw follow from the wrist and the axis alone, so the bound
            # on their turn is all their margin; the planar joints get the fixed margin too.
            loose = slack_m > 0.0
            ok = (_within(theta, lo[0], hi[0], turn if loose else widen_rad)
                  & _within(yaw, lo[5], hi[5], w_rad - widen_rad if loose else widen_rad)
                  & ~found)
            k = np.flatnonzero(ok)
            if len(k) == 0:
                continue
            cos_yaw = sign * np.maximum(across[k], 1e-12)
            ax = c[k] * axis_in_slew[k, 0] + s[k] * axis_in_slew[k, 1]
            link_x, link_z = ax / cos_yaw, axis_in_slew[k, 2] / cos_yaw  # pitch link's x axis
            r = facing * horizontal[k] - chain.wrist_m * link_x - chain.shoulder_x_m
            h = wrist_in_slew[k, 2] - chain.wrist_m * link_z - chain.shoulder_z_m
            hit, q_planar = _planar(chain, r, h, np.arctan2(link_z, link_x), widen_rad, w_rad[k],
                                    w_m[k], move[k])
            k = k[hit]
            q_out[k, 0], q_out[k, 1:5], q_out[k, 5] = theta[k], q_planar[hit], yaw[k]
            found[k] = True
    return found, q_out, degenerate


def classify(arm: RexArm, chain: ArmChain, tool: str, positions_in_site: np.ndarray,
             axis_in_site: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Decide which targets (N, 3) the tool reaches with its axis along `axis_in_site`.

    Args:
        arm: the arm model.
        chain: its chain (`ArmChain.of_arm`).
        tool: the tool (on the roll axis: `tool_is_on_roll_axis`).
        positions_in_site: the cutting points [m], shape (N, 3).
        axis_in_site: the working direction shared by all targets (normalised here).

    Returns:
        A `Reach` per target, shape (N,), and q, shape (N, 7) [rad, m], a checked solution
        where REACHED.

    Raises:
        UnknownTool: `tool` is not a registered tool.
    """
    p = np.asarray(positions_in_site, dtype=float).reshape(-1, 3)
    a = np.asarray(axis_in_site, dtype=float)
    a = a / np.linalg.norm(a)
    slew = arm.model.jointPlacements[1]
    wrist = p - arm.tool_reach_from_wrist_m(tool) * a
    wrist_in_slew = (wrist - slew.translation) @ slew.rotation  # = R^T (w - t), row-wise
    axis_in_slew = np.broadcast_to(slew.rotation.T @ a, wrist.shape)
    # Strict limits, pulled in a hair so a kept configuration is inside after rounding.
    found, q, degenerate = _solve(chain, wrist_in_slew, axis_in_slew, -1e-9, -1e-9)
    reached = found & _meets(arm, tool, q, p, a)
    verdict = np.full(len(p), Reach.UNDECIDED, dtype=int)
    verdict[reached] = Reach.REACHED
    rest = np.flatnonzero(~reached & ~degenerate)
    slack = POSITION_TOL_M + arm.tool_reach_from_wrist_m(tool) * AXIS_TOL_RAD
    loose, _, _ = _solve(chain, wrist_in_slew[rest], axis_in_slew[rest], WIDEN_RAD, WIDEN_M, slack)
    verdict[rest[~loose]] = Reach.MISSED
    return verdict, q


def _meets(arm: RexArm, tool: str, qs: np.ndarray, p: np.ndarray, a: np.ndarray) -> np.ndarray:
    """Which configurations are within the joint limits and put the tool on its target."""
    inside = np.all((qs >= arm.q_lower) & (qs <= arm.q_upper), axis=1)
    rots, trans = arm.joint_placements_batch(qs)
    frame = arm.model.frames[arm.tcp_frame(tool)]
    r_joint, t_joint = rots[:, frame.parentJoint], trans[:, frame.parentJoint]
    tcp = t_joint + r_joint @ frame.placement.translation
    axis = r_joint @ frame.placement.rotation[:, 2]
    angle = np.arccos(np.clip(axis @ a, -1.0, 1.0))
    return inside & (np.linalg.norm(tcp - p, axis=1) < POSITION_TOL_M) & (angle < AXIS_TOL_RAD)
