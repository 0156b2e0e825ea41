"""A tool's local planner, found through the registry and imported when first used."""

from __future__ import annotations

import importlib
from functools import cache
from typing import Protocol, cast

from robot.clearance import Box
from robot.tools.passes import Element, PassPlan
from robot.tools.registry import tool_spec


class LocalPlanner(Protocol):
    """What a tool's planner module offers: its passes through a volume."""

    def plan_passes(self, volume: Box, heading: str, element_m: Element) -> list[PassPlan]:
        """Ordered passes working `volume` along `heading` with an element of element_m [m].

        Args:
            volume: the box to work (remove, or scan) [m].
            heading: the tool axis, one of HEADINGS.
            element_m: the element (reach_x, reach_y, reach_z) [m], each positive.

        Returns:
            The passes in working order, each with its swept box and targets.

        Raises:
            RobotError: an element size that is not positive, or a heading the tool cannot
                work along (`UnknownHeading` for a name not in HEADINGS).
        """
        ...


@cache
def local_planner(tool: str) -> LocalPlanner:
    """The local planner of `tool` (the module its `ToolSpec.planner` names).

    Args:
        tool: a registered tool name.

    Returns:
        The planner module.

    Raises:
        UnknownTool: `tool` is not registered.
    """
    return cast(LocalPlanner, importlib.import_module(tool_spec(tool).planner))
