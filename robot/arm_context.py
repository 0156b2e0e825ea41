"""What planning keeps per arm between calls, held on the arm instead of in module caches.

As pink keeps its state on its Configuration: the IK solver, each tool's collision geometry
arrays, the soil pieces per free-space prefix and their culling arrays, and the joint radii
that bound how far a leg moves the arm.

Everything here is a pure function of the arm and its inputs, memoised: a fresh context gives
the same answers, only slower.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from robot.boxes import SOIL_PREFIXES, Box, Lru, SoilCache

if TYPE_CHECKING:
    from robot.clearance import Boxes, ToolGeometry
    from robot.ik import ToolIk

SOIL_ARRAYS = 64  # soil piece sets kept as culling arrays (least recently used dropped)
JOINT_RADII = 512  # configurations whose joint radii are kept (legs share their ends)


class ArmContext:
    """Per-arm planning state; one per RexArm (`arm.context`), not thread-safe like the arm."""

    def __init__(self) -> None:
        self.ik: ToolIk | None = None  # made by robot.motion.ik_for on first use
        self.tool_geometry: dict[str, ToolGeometry] = {}  # by tool, made by robot.clearance
        self.soil: SoilCache = SoilCache(SOIL_PREFIXES)
        self.soil_arrays: Lru[tuple[Box, tuple[Box, ...]], Boxes] = Lru(SOIL_ARRAYS)
        # tool point's distance from each revolute joint, by (tool, q bytes): robot.motion
        self.joint_radii: Lru[tuple[str, bytes], np.ndarray] = Lru(JOINT_RADII)
