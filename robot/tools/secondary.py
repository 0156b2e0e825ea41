"""Secondary excavator: an air-knife lance (slow, fine, harmless); the jet cuts ahead of it."""

from __future__ import annotations

from robot.clearance import Box
from robot.tools.digging import dig_passes
from robot.tools.passes import Element, PassPlan, ToolGeometry

GEOMETRY = ToolGeometry(shank_length_m=1.5, zone_length_m=0.12, zone_width_m=0.1)  # as in the URDF
JET_REACH_M = 0.1  # the cutting point lies this far ahead of the nozzle


def plan_passes(volume: Box, heading: str, element_m: Element) -> list[PassPlan]:
    """Ordered passes working `volume` along `heading`; horizontal headings advance a face."""
    return dig_passes(volume, heading, element_m)
