"""What planning keeps per arm between calls, held on the arm instead of in module caches.

As pink keeps its state on its Configuration: the IK solver, each tool's collision geometry
arrays, the soil pieces per free-space prefix and their culling arrays.

Everything here is a pure function of the arm and its inputs, memoised: a fresh context gives
the same answers, only slower.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from robot.boxes import SOIL_PREFIXES, Box, Lru, SoilCache

if TYPE_CHECKING:
    from robot.clearance import Boxes, ToolGeometry
    from robot.ik import ToolIk

SOIL_ARRAYS = 64  # soil piece sets kept as culling arrays (least recently used dropped)


class ArmContext:
    """Per-arm planning state; one per RexArm (`arm.context`), not thread-safe like the arm."""

    def __init__(self) -> None:
        self.ik: ToolIk | None = None  # made by robot.motion.ik_for on first use
        self.tool_geometry: dict[str, ToolGeometry] = {}  # by tool, made by robot.clearance
        self.soil: SoilCache = SoilCache(SOIL_PREFIXES)
        self.soil_arrays: Lru[tuple[Box, tuple[Box, ...]], Boxes] = Lru(SOIL_ARRAYS)
