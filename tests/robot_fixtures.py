"""Shared fixtures for the robot tests: the arm is loaded once per session."""

from __future__ import annotations

import numpy as np
import pytest

from robot.clearance import Box
from robot.model import RexArm, TruckPlacement

SITE_FT_M = 1.524  # the paper's 5 ft site
PLACEMENT = TruckPlacement(-0.9, 0.762, 0.0)
SITE = Box((0.0, 0.0, -SITE_FT_M), (SITE_FT_M, SITE_FT_M, 0.0), "site")
DOWN = (0.0, 0.0, -1.0)


@pytest.fixture(scope="session")
def arm() -> RexArm:
    """Return the REX arm with the truck at the designed placement."""
    return RexArm.load(PLACEMENT)


def site_grid(n: int, margin_m: float = 0.05) -> np.ndarray:
    """Return an n x n x n grid of points inside the paper site [m]."""
    axis = np.linspace(margin_m, SITE_FT_M - margin_m, n)
    depth = np.linspace(-SITE_FT_M + margin_m, -margin_m, n)
    return np.array([(x, y, z) for x in axis for y in axis for z in depth])
