"""The excavators' local planner: layers top-down going down, slices when advancing a face."""

from __future__ import annotations

import numpy as np

from robot.clearance import Box
from robot.motion import ToolTarget
from robot.tools.passes import (
    Element,
    PassPlan,
    band_centre,
    bands,
    centres,
    check_element,
    check_heading,
)

# Working down, an auger or a lance may lean a few degrees off plumb (the cutting point stays on
# target): deep next to a hole's far wall the arm cannot hold the tool plumb and its telescope out
# of the wall. Horizontal headings keep their exact axis (the air knife plunges instead).
PLUMB_TOLERANCE_RAD = float(np.radians(5.0))


def _target(
    p: tuple[float, float, float], axis: tuple[float, float, float], tolerance_rad: float = 0.0,
    slide_m: tuple[float, float, float] = (0.0, 0.0, 0.0),
) -> ToolTarget:
    # plain floats in, no array per target: a run makes thousands of targets
    return ToolTarget(p, axis, tolerance_rad, slide_m)


def _slack(extent: float, width: float) -> float:
    """How far a tool `width` wide may slide across a pass `extent` wide and still cover it.

    Half the overhang, so the cut still overlaps both sides of the pass with margin.
    """
    return float(max(0.0, (width - extent) / 4))


def dig_passes(volume: Box, heading: str, element_m: Element) -> list[PassPlan]:
    """Plan the passes that remove `volume` with an excavator working along `heading`.

    Down: layers of thickness reach_z from the top, each rastered boustrophedon in strips along x
    of width reach_y, targets at element centres (spacing reach_x) on the layer's floor.
    Horizontal (+-x, +-y): slices of depth reach_z along the heading from the near face, each
    worked top-down in rows with targets on the slice's far face. Across the face the element is
    reach_y wide and reach_x high for +-x, reach_x wide and reach_y high for +-y.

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
    rx, ry, rz = check_element(element_m)
    axis_v = check_heading(heading)
    axis = (float(axis_v[0]), float(axis_v[1]), float(axis_v[2]))
    lo, hi = np.asarray(volume.lo, dtype=float), np.asarray(volume.hi, dtype=float)
    if heading == "down":
        return _layers(volume.name, lo, hi, (rx, ry, rz), axis)
    return _slices(volume.name, lo, hi, heading, (rx, ry, rz), axis)


def _layers(name: str, lo: np.ndarray, hi: np.ndarray, element_m: Element,
            axis: tuple[float, float, float]) -> list[PassPlan]:
    """`dig_passes` down: layers from the top, each in strips along x, boustrophedon.

    The strips and their targets' x are the same in every layer: found once.
    """
    rx, ry, rz = element_m
    xs = centres(lo[0], hi[0], rx)
    xs_back = xs[::-1]
    x_slack = _slack(float(hi[0] - lo[0]), rx)
    x_lo, x_hi = float(lo[0]), float(hi[0])
    strips = [(y_lo, y_hi, band_centre((y_lo, y_hi), lo[1], hi[1], ry), _slack(y_hi - y_lo, ry))
              for y_lo, y_hi in bands(lo[1], hi[1], ry)]
    label = f"{name}:layer"
    plans: list[PassPlan] = []
    for z_lo, z_hi in reversed(bands(lo[2], hi[2], rz)):
        for k, (y_lo, y_hi, y_c, y_slack) in enumerate(strips):
            slide = (x_slack, y_slack, 0.0)
            targets = tuple(_target((float(x), y_c, z_lo), axis, PLUMB_TOLERANCE_RAD, slide)
                            for x in (xs if k % 2 == 0 else xs_back))
            plans.append(PassPlan(Box((x_lo, y_lo, z_lo), (x_hi, y_hi, z_hi), label), targets))
    return plans


def _slices(name: str, lo: np.ndarray, hi: np.ndarray, heading: str, element_m: Element,
            axis: tuple[float, float, float]) -> list[PassPlan]:
    """`dig_passes` along a horizontal heading: slices from the near face, each top-down."""
    rx, ry, rz = element_m
    along = 0 if heading in ("+x", "-x") else 1
    across = 1 - along
    wide, high = (ry, rx) if along == 0 else (rx, ry)
    sign = 1.0 if heading.startswith("+") else -1.0
    slices = bands(lo[along], hi[along], rz)
    slices = slices if sign > 0 else slices[::-1]
    cs_fwd = centres(lo[across], hi[across], wide)  # the same across every row
    rows = [(z_lo, z_hi, band_centre((z_lo, z_hi), lo[2], hi[2], high))
            for z_lo, z_hi in reversed(bands(lo[2], hi[2], high))]
    label = f"{name}:slice"
    plans: list[PassPlan] = []
    for s_lo, s_hi in slices:
        face = s_hi if sign > 0 else s_lo
        for k, (z_lo, z_hi, z_c) in enumerate(rows):
            face_targets: list[ToolTarget] = []
            for c in (cs_fwd if k % 2 == 0 else cs_fwd[::-1]):
                p = [0.0, 0.0, z_c]
                p[along], p[across] = face, c
                face_targets.append(_target((float(p[0]), float(p[1]), float(p[2])), axis))
            box_lo, box_hi = [float(v) for v in lo], [float(v) for v in hi]
            box_lo[along], box_hi[along] = s_lo, s_hi
            box_lo[2], box_hi[2] = z_lo, z_hi
            swept = Box((box_lo[0], box_lo[1], box_lo[2]), (box_hi[0], box_hi[1], box_hi[2]),
                        label)
            plans.append(PassPlan(swept, tuple(face_targets)))
    return plans
