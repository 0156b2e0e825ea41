"""Tool IK: damped least squares with joint limits, seeded from the current state, with restarts.

Targets are a position plus a tool axis (roll free) or a full pose, in the site frame. The first
attempt starts from the caller's configuration (a small move converges in a few iterations); then
an analytic seed from the arm's planar geometry; then random restarts from a seeded RNG, so the
same inputs always give the same answer on one machine. Not to the bit on every machine: the
BLAS's kernel for the CPU, libm's variant (with FMA or not) and numpy's SIMD kernels (the
seed's arctan2, arccos, arcsin) move the last bits of q, and far more where no attempt converges.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from operator import gt, lt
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


try:  # np.clip's own ufunc, without its ~1.5 us of Python wrappers (fromnumeric, _methods)
    from numpy._core.umath import clip as _clip  # type: ignore[attr-defined]
except ImportError:  # pragma: no cover - a numpy without the private module
    _clip = np.clip

_DAMP6 = DAMPING * np.eye(6)  # adding 0.0 off the diagonal changes nothing


def _axis_error(
    nx: float, ny: float, nz: float, gx: float, gy: float, gz: float
) -> tuple[float, float, float]:
    """Angular velocity (site frame) that turns axis (nx, ny, nz) onto (gx, gy, gz) [rad].

    On floats: numpy's operations on 3-vectors in the same order (np.cross's six products, a
    3-term dot summed left to right, libm's atan2), at a quarter of the cost. The numpy form's
    bits where its dots sum so and np.arctan2 is libm's (numpy's AVX-512 arctan2 is not: an ulp
    off in about 1 % of angles); tests/test_robot_ik_exact.py holds it to them there.
    """
    cx, cy, cz = ny * gz - nz * gy, nz * gx - nx * gz, nx * gy - ny * gx
    s, c = math.sqrt(cx * cx + cy * cy + cz * cz), nx * gx + ny * gy + nz * gz
    if s < 1e-12:
        if c > 0:
            return 0.0, 0.0, 0.0
        perp = np.cross([nx, ny, nz], [1.0, 0.0, 0.0] if abs(nx) < 0.9 else [0.0, 1.0, 0.0])
        px, py, pz = (np.pi * perp / np.linalg.norm(perp)).tolist()
        return px, py, pz
    angle = math.atan2(s, c)
    return cx / s * angle, cy / s * angle, cz / s * angle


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
        self._tcp: dict[str, int] = {}  # tool -> tcp frame id, asked on every solve
        # Within 1e-9 of a limit a joint counts as at it (the arm's limits are fixed at load).
        self._pin_bounds = ((arm.q_lower + 1e-9).tolist(), (arm.q_upper - 1e-9).tolist())
        # where the last solve converged: (tcp frame, q bytes, its Jacobian, its placement rows)
        self._last: tuple[int, bytes, np.ndarray, list[list[float]]] | None = None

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

        Args:
            tool: the mounted tool, whose tcp frame is solved for.
            position_in_site: the cutting point's goal in the site frame [m].
            axis_in_site: the tool axis's goal direction (any length; unused with a rotation).
            q_seed: the configuration the first attempt starts from [rad, m].
            rotation_in_site: the tcp frame's goal orientation, or None for axis only.

        Returns:
            The solution, or the best configuration found with why it failed
            (`out_of_reach` outside the envelope, `joint_limit`, `singular`).

        Raises:
            ShapeError: q_seed is not of the arm's nq joints (`RexArm.check_q`).
        """
        arm = self.arm
        fid = self._tcp.get(tool)
        if fid is None:
            fid = self._tcp[tool] = arm.tcp_frame(tool)
        p_goal = np.asarray(position_in_site, dtype=float)
        if rotation_in_site is not None:
            r_goal = np.asarray(rotation_in_site, dtype=float)
            a_goal = r_goal[:, 2].copy()
        else:
            r_goal = None
            a_goal = np.asarray(axis_in_site, dtype=float)
            a_goal = a_goal / _norm(a_goal)
        q0 = arm.check_q(q_seed)
        if not arm.within_envelope(p_goal, a_goal, tool):
            return IkResult(q0.copy(), False, "out_of_reach", float(np.inf), float(np.inf), 0, 0)
        best: tuple[float, np.ndarray, float, float] | None = None
        iterations = 0
        rng: np.random.Generator | None = None
        for attempt in range(self.restarts + 2):
            if attempt == 0:
                q = _clip(q0, arm.q_lower, arm.q_upper)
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
        lo_pin, hi_pin = self._pin_bounds
        # The 3-vector arithmetic is on floats: numpy's elementwise operations and 3-term dots
        # in the same order give the same bits (tests/test_robot_ik_exact.py), and each numpy
        # call on three numbers costs a microsecond. Products of matrices stay numpy's (BLAS).
        px, py, pz = p_goal.tolist()
        gx, gy, gz = a_goal.tolist()
        e_p = e_a = np.inf
        # A solve most often starts where the last one ended (the next target of a path), so
        # the Jacobian and placement found there are taken again, not computed again.
        last = self._last if r_goal is None else None
        start = q.tobytes() if last is not None else b""
        for it in range(self.max_iterations + 1):  # the last one only checks the last step
            if it == 0 and last is not None and last[0] == fid and last[1] == start:
                jac, tcp = last[2].copy(), last[3]
            else:
                jac = pin.computeFrameJacobian(model, data, q, fid, pin.LOCAL_WORLD_ALIGNED)
                pose = pin.updateFramePlacement(model, data, fid)
                tcp = pose.homogeneous.tolist()
            (_, _, nx, tx), (_, _, ny, ty), (_, _, nz, tz), _ = tcp
            ex, ey, ez = px - tx, py - ty, pz - tz
            if r_goal is None:
                wx, wy, wz = _axis_error(nx, ny, nz, gx, gy, gz)
            else:
                wx, wy, wz = pin.log3(r_goal @ pose.rotation.T).tolist()
            e_p = math.sqrt(ex * ex + ey * ey + ez * ez)  # = _norm(err[:3])
            e_a = math.sqrt(wx * wx + wy * wy + wz * wz)
            if e_p < POSITION_TOL_M and e_a < AXIS_TOL_RAD:
                self._last = (fid, q.tobytes(), jac, tcp)
                return q, True, it, e_p, e_a
            if it >= self.max_iterations:
                break
            if r_goal is None:
                # Roll about the tool axis is free: drop that direction from the angular rows.
                proj = np.array([[1.0 - nx * nx, 0.0 - nx * ny, 0.0 - nx * nz],  # I - n n^T
                                 [0.0 - ny * nx, 1.0 - ny * ny, 0.0 - ny * nz],
                                 [0.0 - nz * nx, 0.0 - nz * ny, 1.0 - nz * nz]])
                jac[3:] = proj @ jac[3:]  # in place: = np.vstack([jac[:3], proj @ jac[3:]])
            err = np.array([ex, ey, ez, wx, wy, wz])
            dq = _dls_step(jac, err)
            # Joints pinned at a limit and pushed outward are frozen, and the rest re-solved.
            # (Comparisons on floats: cheaper than numpy calls on seven numbers, the same answer.)
            # The common case, every joint clear of its limits, is two C-level passes.
            steps, q_now = dq.tolist(), q.tolist()
            clear = all(map(gt, q_now, lo_pin)) and all(map(lt, q_now, hi_pin))
            pinned = [] if clear else [
                (x <= lo_x and d < 0) or (x >= hi_x and d > 0)
                for x, d, lo_x, hi_x in zip(q_now, steps, lo_pin, hi_pin, strict=True)]
            if any(pinned):
                free = ~np.array(pinned)
                dq = np.zeros(len(steps))  # = np.zeros_like(dq), without its wrapper
                dq[free] = _dls_step(jac[:, free], err)
                steps = dq.tolist()
            biggest = max(map(abs, steps))
            if biggest > MAX_STEP_RAD:
                dq *= MAX_STEP_RAD / biggest
            q = _clip(q + dq, lo, hi)  # = np.minimum(np.maximum(q + dq, lo), hi), one call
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
    """Return an approximate solution from the planar boom-stick-telescope geometry (elbow up).

    Args:
        arm: the arm.
        tool: the mounted tool (its reach from the wrist).
        position_in_site: the cutting point's goal in the site frame [m].
        axis_in_site: the tool axis's goal, a unit vector.

    Returns:
        A configuration within the joint limits [rad, m].
    """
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
