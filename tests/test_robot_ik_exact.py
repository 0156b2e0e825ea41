"""The IK's shortcuts are bit-exact: its solve is np.linalg.solve's, a tool's reach is constant."""

from __future__ import annotations

import numpy as np

from robot.ik import _solve
from robot.model import RexArm, TruckPlacement


def test_solve_is_numpy_solve_bit_for_bit() -> None:
    """On damped normal matrices like the DLS step's, both give the same bytes."""
    rng = np.random.default_rng(3)
    for n in (3, 6):
        for _ in range(50):
            jac = rng.normal(size=(n, 7))
            a, b = jac @ jac.T + 1e-3 * np.eye(n), rng.normal(size=n)
            assert _solve(a, b).tobytes() == np.linalg.solve(a, b).tobytes()


def test_tool_reach_is_the_same_every_call() -> None:
    """The memoised reach from the wrist equals a fresh arm's first answer, per tool."""
    placement = TruckPlacement(-2.5, 1.5, 0.0)
    warm = RexArm.load(placement)
    for tool in warm.tool_names:
        first = warm.tool_reach_from_wrist_m(tool)
        assert warm.tool_reach_from_wrist_m(tool) == first
        assert RexArm.load(placement).tool_reach_from_wrist_m(tool) == first > 0.0
