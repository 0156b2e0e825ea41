"""Tool IK: damped least squares with joint limits, seeded from the current state, with restarts.

Targets are a position plus a tool axis (roll free) or a full pose, in the site frame. The first
attempt starts from the caller's configuration (a small move converges in a few iterations); then
an analytic seed from the arm's planar geometry; then random restarts from a seeded RNG, so the
same inputs always give the same answer.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
import pinocchio as pin

from robot.model import RexArm

IkFailure = Literal["out_of_reach", "joint_limit", "singular"]
POSITION_TOL_M = 5e-4
AXIS_TOL_RAD = 1e-3
MAX_STEP_RAD = 0.4  # largest joint change per iteration; keeps DLS in its linear range
DAMPING = 1e-3
# No posture step: the arm is redundant for a position + axis target (telescope extension against
# boom and stick), and the solver returns the first configuration that meets the target. A null-
# space step toward a steeper telescope was here until session 4; it read the telescope's Jacobian
# with getFrameJacobian after computeFrameJacobian, which leaves data.J zero, so it never moved
# (zero in all 25,401 calls of 8 runs) and cost a fifth of IK. A working one changes every plan,
# the paper's reproduction included: a deliberate change for later, not a speed-up.


@dataclass(frozen=True, eq=False)
class IkResult:
    """Outcome of one IK solve; `q` is the best configuration found even when not converged."""

    q: np.ndarray
    converged: bool
    reason: IkFailure | None  # None when converged
    position_error_m: float
    axis_error_rad: float
    iterations: int  # over all attempts
    attempts: int = field(default=1)


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """np.cross for two 3-vectors, bit for bit, without its axis handling (~10x faster)."""
    a0, a1, a2 = a.tolist()
    b0, b1, b2 = b.tolist()
    return np.array([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])


def _norm(v: np.ndarray) -> float:
    """np.linalg.norm of a 1-d array, bit for bit (it is sqrt(v.dot(v))), without its checks."""
    return math.sqrt(v.dot(v))


try:  # np.linalg.solve's own gufunc (the same LAPACK call), without its ~10 us of checks
    from numpy.linalg import _umath_linalg

    def _solve(a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """np.linalg.solve(a, b) for a float square a and a 1-d b, bit for bit."""
        return np.asarray(_umath_linalg.solve1(a, b, signature="dd->d"))
except ImportError:  # pragma: no cover - a numpy without the private module
    _solve = np.linalg.solve


_EYE3 = np.eye(3)
_DAMP6 = DAMPING * np.eye(6)  # adding 0.0 off the diagonal changes nothing


def _axis_error(axis_now: np.ndarray, axis_goal: np.ndarray) -> np.ndarray:
    """Angular velocity (site frame) that turns axis_now onto axis_goal, magnitude = the angle."""
    cross = _cross(axis_now, axis_goal)
    s, c = _norm(cross), float(axis_now @ axis_goal)
    if s < 1e-12:
        if c > 0:
            return np.zeros(3)
        perp = np.cross(axis_now, [1.0, 0.0, 0.0] if abs(axis_now[0]) < 0.9 else [0.0, 1.0, 0.0])
        return np.pi * perp / np.linalg.norm(perp)
    return cross / s * np.arctan2(s, c)


class ToolIk:
    """IK for one arm; holds the RNG-free scratch state so repeated solves allocate little."""

    def __init__(
        self,
        arm: RexArm,
        max_iterations: int = 60,
        restarts: int = 8,
        seed: int = 0,
    ):
        self.arm = arm
        self.max_iterations = max_iterations
        self.restarts = restarts
        self.seed = seed

    def solve(
        self,
        tool: str,
        position_in_site: np.ndarray,
        axis_in_site: np.ndarray,
        q_seed: np.ndarray,
        rotation_in_site: np.ndarray | None = None,
    ) -> IkResult:
        """Solve for the tool's cutting point at a position with its axis along `axis_in_site`.

        With `rotation_in_site` (3x3, the tcp frame's full orientation) the roll is fixed too.
        """
        arm = self.arm
        fid = arm.tcp_frame(tool)
        p_goal = np.asarray(position_in_site, dtype=float)
        if rotation_in_site is not None:
            r_goal = np.asarray(rotation_in_site, dtype=float)
            a_goal = r_goal[:, 2].copy()
        else:
            r_goal = None
            a_goal = np.asarray(axis_in_site, dtype=float)
            a_goal = a_goal / np.linalg.norm(a_goal)
        q0 = arm.check_q(q_seed)
        if not arm.within_envelope(p_goal, a_goal, tool):
            return IkResult(q0.copy(), False, "out_of_reach", float(np.inf), float(np.inf), 0, 0)
        best: tuple[float, np.ndarray, float, float] | None = None
        iterations = 0
        rng: np.random.Generator | None = None
        for attempt in range(self.restarts + 2):
            if attempt == 0:
                q = np.clip(q0, arm.q_lower, arm.q_upper)
            elif attempt == 1:
                q = analytic_seed(arm, tool, p_goal, a_goal)
            else:
                rng = rng or np.random.default_rng(self.seed)
                q = rng.uniform(arm.q_lower, arm.q_upper)
            q, ok, its, e_p, e_a = self._dls(fid, q, p_goal, a_goal, r_goal)
            iterations += its
            if ok:
                return IkResult(q, True, None, e_p, e_a, iterations, attempt + 1)
            score = e_p + 0.5 * e_a
            if best is None or score < best[0]:
                best = (score, q, e_p, e_a)
        assert best is not None
        _, q, e_p, e_a = best
        return IkResult(q, False, self._why(fid, q), e_p, e_a, iterations, self.restarts + 2)

    def _dls(
        self,
        fid: int,
        q: np.ndarray,
        p_goal: np.ndarray,
        a_goal: np.ndarray,
        r_goal: np.ndarray | None,
    ) -> tuple[np.ndarray, bool, int, float, float]:
        arm, model, data = self.arm, self.arm.model, self.arm.data
        lo, hi = arm.q_lower, arm.q_upper
        lo_pin, hi_pin = (lo + 1e-9).tolist(), (hi - 1e-9).tolist()
        e_p = e_a = np.inf
        for it in range(self.max_iterations + 1):  # the last one only checks the last step
            jac = pin.computeFrameJacobian(model, data, q, fid, pin.LOCAL_WORLD_ALIGNED)
            pose = pin.updateFramePlacement(model, data, fid)
            err = np.empty(6)
            err[:3] = p_goal - pose.translation
            axis_now = pose.rotation[:, 2]
            if r_goal is None:
                err[3:] = _axis_error(axis_now, a_goal)
                # Roll about the tool axis is free: drop that direction from the angular rows.
                proj = _EYE3 - axis_now[:, None] * axis_now[None, :]  # = np.outer, cheaper
                jac[3:] = proj @ jac[3:]  # in place: = np.vstack([jac[:3], proj @ jac[3:]])
            else:
                err[3:] = pin.log3(r_goal @ pose.rotation.T)
            e_p, e_a = _norm(err[:3]), _norm(err[3:])
            if e_p < POSITION_TOL_M and e_a < AXIS_TOL_RAD:
                return q, True, it, e_p, e_a
            if it >= self.max_iterations:
                break
            dq = _dls_step(jac, err)
            # Joints pinned at a limit and pushed outward are frozen, and the rest re-solved.
            # (Seven comparisons on floats: cheaper than seven numpy calls, the same answer.)
            steps = dq.tolist()
            pinned = [(x <= lo_x and d < 0) or (x >= hi_x and d > 0)
                      for x, d, lo_x, hi_x in zip(q.tolist(), steps, lo_pin, hi_pin, strict=True)]
            if any(pinned):
                free = ~np.array(pinned)
                dq = np.zeros_like(dq)
                dq[free] = _dls_step(jac[:, free], err)
                steps = dq.tolist()
            biggest = max(map(abs, steps))
            if biggest > MAX_STEP_RAD:
                dq *= MAX_STEP_RAD / biggest
            q = np.minimum(np.maximum(q + dq, lo), hi)  # = np.clip, cheaper
        return q, False, self.max_iterations, e_p, e_a

    def _why(self, fid: int, q: np.ndarray) -> IkFailure:
        arm = self.arm
        at_limit = (q <= arm.q_lower + 1e-6) | (q >= arm.q_upper - 1e-6)
        if at_limit.any():
            return "joint_limit"
        jac = arm.frame_jacobian(q, fid)
        if np.linalg.svd(jac[:3], compute_uv=False)[-1] < 1e-2:
            return "singular"
        return "out_of_reach"


def _dls_step(jac: np.ndarray, err: np.ndarray) -> np.ndarray:
    jjt = jac @ jac.T + _DAMP6
    return np.asarray(jac.T @ _solve(jjt, err))


def analytic_seed(
    arm: RexArm, tool: str, position_in_site: np.ndarray, axis_in_site: np.ndarray
) -> np.ndarray:
    """Return an approximate solution from the planar boom-stick-telescope geometry (elbow up)."""
    base = arm.model.jointPlacements[1]  # slew joint in site; its z is the bed height
    p = base.actInv(position_in_site)
    a = base.rotation.T @ axis_in_site
    jp = arm.model.jointPlacements
    wrist = p - arm.tool_reach_from_wrist_m(tool) * a - float(jp[6].translation[0]) * a
    slew = float(np.arctan2(wrist[1], wrist[0]))
    r = float(np.hypot(wrist[0], wrist[1])) - float(jp[2].translation[0])
    h = float(wrist[2] - jp[2].translation[2])
    dist = float(np.hypot(r, h))
    boom_len = float(jp[3].translation[0])
    stick0 = float(jp[4].translation[0] + jp[5].translation[0])
    q = np.clip(arm.q_stow.copy(), arm.q_lower, arm.q_upper)
    q[0] = slew
    for d in (0.6, 0.2, 1.0, 1.2, 0.0):
        length = stick0 + d
        if not abs(boom_len - length) <= dist <= boom_len + length:
            continue
        elbow = np.arccos(
            np.clip((boom_len**2 + length**2 - dist**2) / (2 * boom_len * length), -1, 1)
        )
        at_shoulder = np.arccos(
            np.clip((boom_len**2 + dist**2 - length**2) / (2 * boom_len * dist), -1, 1)
        )
        boom, fold = np.arctan2(h, r) + at_shoulder, np.pi - elbow
        if arm.q_lower[1] <= boom <= arm.q_upper[1] and arm.q_lower[2] <= fold <= arm.q_upper[2]:
            q[1], q[2], q[3] = boom, fold, d
            break
    stick_elev = q[1] - q[2]
    c, s = np.cos(slew), np.sin(slew)
    a_plane = np.array([c * a[0] + s * a[1], -s * a[0] + c * a[1], a[2]])
    ce, se = np.cos(stick_elev), np.sin(stick_elev)
    a_stick = np.array(
        [ce * a_plane[0] + se * a_plane[2], a_plane[1], -se * a_plane[0] + ce * a_plane[2]]
    )
    q[5] = np.arcsin(np.clip(a_stick[1], -1.0, 1.0))
    q[4] = np.arctan2(-a_stick[2], a_stick[0])
    q[6] = 0.0
    return np.clip(q, arm.q_lower, arm.q_upper)
