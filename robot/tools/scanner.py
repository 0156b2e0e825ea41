"""Scanner: a flat sensor array swept boustrophedon at a stand-off above the domain's top face."""

from __future__ import annotations

import numpy as np

from robot.clearance import Box
from robot.errors import RobotError
from robot.motion import ToolTarget
from robot.tools.passes import (
    Element,
    PassPlan,
    band_centre,
    bands,
    check_element,
    check_heading,
)

HEAD_SIZE_M = (0.6, 0.6, 0.08)  # the array in the URDF: footprint x, y and thickness [m]
DOWN = (0.0, 0.0, -1.0)


def plan_passes(volume: Box, heading: str, element_m: Element) -> list[PassPlan]:
    """Lanes along x over the top face; element_m = (head_x, head_y, standoff) [m].

    Each lane is one pass with targets at its two ends (sensor centre at the stand-off height,
    facing down); `swept` is the head's swept volume in air above the lane.

    Args:
        volume: the box to scan [m].
        heading: `down` (the only heading the scanner has).
        element_m: the head's x and y and the stand-off above the top face [m], each positive.

    Returns:
        One pass per lane, alternating direction.

    Raises:
        RobotError: an element size that is not positive, or a heading other than `down`.
        UnknownHeading: `heading` is not one of HEADINGS.
    """
    head_x, head_y, standoff = check_element(element_m)
    if heading != "down":
        check_heading(heading)
        raise RobotError(f"the scanner looks down only, got heading {heading!r}")
    lo, hi = np.asarray(volume.lo, dtype=float), np.asarray(volume.hi, dtype=float)
    z = float(hi[2] + standoff)
    x_first = float(min(lo[0] + head_x / 2, (lo[0] + hi[0]) / 2))
    x_last = float(max(hi[0] - head_x / 2, x_first))
    plans = []
    for k, (y_lo, y_hi) in enumerate(bands(lo[1], hi[1], head_y)):
        # the head's centre stays half a head inside the volume, so its housing clears the walls
        y_c = band_centre((y_lo, y_hi), float(lo[1]), float(hi[1]), head_y)
        ends = [ToolTarget((x_first, y_c, z), DOWN), ToolTarget((x_last, y_c, z), DOWN)]
        ends = ends if k % 2 == 0 else ends[::-1]
        swept = Box((float(lo[0]), y_lo, z), (float(hi[0]), y_hi, z + HEAD_SIZE_M[2]),
                    f"{volume.name}:lane")
        plans.append(PassPlan(swept, tuple(ends)))
    return plans
