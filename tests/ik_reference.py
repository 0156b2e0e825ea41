"""The IK solver as it was at session 5's start (numpy on 3-vectors), kept as the oracle.

robot.ik's ToolIk does the same operations on floats; tests/test_robot_ik_exact.py holds its
answers to this one's byte for byte. The helpers that did not change (the linear solve, the
norm, the DLS step, the analytic seed, IkResult) are robot.ik's own.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from robot.ik import (
    AXIS_TOL_RAD,
    MAX_STEP_RAD,
    POSITION_TOL_M,
    IkResult,
    ToolIk,
    _dls_step,
    _norm,
    analytic_seed,
)

_EYE3 = np.eye(3)


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """np.cross for two 3-vectors, bit for bit, without its axis handling (~10x faster)."""
    a0, a1, a2 = a.tolist()
    b0, b1, b2 = b.tolist()
    return np.array([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])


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


class ReferenceIk(ToolIk):
    """Session 5's starting ToolIk: solve and _dls verbatim (the settings and _why are ToolIk's)."""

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
