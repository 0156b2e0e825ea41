"""What clearance checkers keep per arm between plans: culling arrays, coal's query objects.

A command's passes share its buried boxes and most of its soil, so their culling arrays (and
the coal shapes built from them) are kept on the arm's context (`robot.arm_context`), as are
one coal distance request and result. Each is a pure function of its key: a fresh context
gives the same arrays, only slower.
"""

from __future__ import annotations

import coal

from robot.boxes import Box, Lru, soil_boxes
from robot.culling import Boxes
from robot.model import RexArm

SOIL_ARRAYS = 64  # soil piece sets kept as culling arrays (least recently used dropped)
OBSTACLE_ARRAYS = 16  # sets of buried boxes kept as culling arrays


class _SoilArrays(Lru[tuple[Box, tuple[Box, ...]], Boxes]):
    """The soil's culling arrays per (site, free space), least recently used dropped."""


class _ObstacleArrays(Lru[tuple[Box, ...], Boxes]):
    """The buried boxes' arrays and coal shapes per set of boxes, least recently used dropped.

    A command's passes share one set.
    """


def obstacle_arrays(arm: RexArm, boxes: tuple[Box, ...]) -> Boxes:
    """The buried boxes' culling arrays, kept on the arm's context per set of boxes.

    Args:
        arm: the arm whose context keeps them.
        boxes: the buried boxes, in the order a checker measures them.

    Returns:
        Their culling arrays (and the coal shapes made from them as they are asked for).
    """
    arrays = arm.context.made(_ObstacleArrays, lambda: _ObstacleArrays(OBSTACLE_ARRAYS))
    return arrays.get_or_make(boxes, lambda: Boxes(boxes))


class CoalQuery:
    """A coal distance request and result, kept per arm: making them costs more than a query."""

    def __init__(self) -> None:
        self.pair = (coal.DistanceRequest(), coal.DistanceResult())


def soil_arrays(arm: RexArm, site: Box, free_space: tuple[Box, ...]) -> Boxes:
    """The soil's culling arrays, kept on the arm's context per (site, free space).

    Args:
        arm: the arm whose context keeps them (and the soil's pieces per free-space prefix).
        site: the site box [m].
        free_space: the boxes excavated so far, with the pass under way, in order.

    Returns:
        The soil's pieces as culling arrays.
    """
    ctx = arm.context
    arrays = ctx.made(_SoilArrays, lambda: _SoilArrays(SOIL_ARRAYS))
    return arrays.get_or_make(
        (site, free_space), lambda: Boxes(soil_boxes(site, free_space, ctx.soil))
    )
