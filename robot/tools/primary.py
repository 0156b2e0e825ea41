"""Primary excavator: an auger (fast, coarse, destructive); its cutting zone is the tip flights."""

from __future__ import annotations

from robot.clearance import Box
from robot.tools.digging import dig_passes
from robot.tools.passes import Element, PassPlan, ToolGeometry

GEOMETRY = ToolGeometry(shank_length_m=0.55, zone_length_m=0.3, zone_width_m=0.3)  # as in the URDF


def plan_passes(volume: Box, heading: str, element_m: Element) -> list[PassPlan]:
    """Ordered passes working `volume` along `heading` with an element of element_m [m]."""
    return dig_passes(volume, heading, element_m)
