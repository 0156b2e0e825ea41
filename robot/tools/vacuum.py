"""Vacuum excavator: an air lance inside a suction nozzle (fast, non-destructive; issue 23).

The lance loosens the soil and the nozzle's air stream carries it off, so the tool removes soil
faster than the air knife alone, with a wider head: its element is the nozzle's bore, and each
pass works one lance depth below the nozzle, as the air knife's does.
"""

from __future__ import annotations

from robot.clearance import Box
from robot.tools.digging import dig_passes
from robot.tools.passes import Element, PassPlan, ToolGeometry

# as in the URDF: a 1.5 m tube, the nozzle's 8 in bore over its last 0.15 m
GEOMETRY = ToolGeometry(shank_length_m=1.5, zone_length_m=0.15, zone_width_m=0.2032)


def plan_passes(volume: Box, heading: str, element_m: Element) -> list[PassPlan]:
    """Ordered passes working `volume` along `heading`; horizontal headings advance a face.

    Args:
        volume: the box to remove [m].
        heading: the tool axis, one of HEADINGS.
        element_m: the element (reach_x, reach_y, reach_z) [m], each positive.

    Returns:
        The passes in working order, each with its swept box and targets.

    Raises:
        RobotError: an element size that is not positive.
        UnknownHeading: `heading` is not one of HEADINGS.
    """
    return dig_passes(volume, heading, element_m)
