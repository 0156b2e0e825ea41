"""Primary excavator: an auger (fast, coarse, destructive); its cutting zone is the tip flights."""

from __future__ import annotations

from robot.clearance import Box
from robot.tools.digging import dig_passes
from robot.tools.passes import Element, PassPlan, ToolGeometry

GEOMETRY = ToolGeometry(shank_length_m=0.55, zone_length_m=0.3, zone_width_m=0.3)  # as in the URDF


def plan_passes(volume: Box, heading: str, element_m: Element) -> list[PassPlan]:
    """Ordered passes working `volume` along `heading` with an element of element_m [m].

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
