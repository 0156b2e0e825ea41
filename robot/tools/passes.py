"""Pass records and the raster geometry shared by the tools' local planners."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from robot.clearance import Box
from robot.errors import RobotError, UnknownHeading
from robot.model import HEADINGS
from robot.motion import ToolTarget

Element = tuple[float, float, float]


@dataclass(frozen=True)
class PassPlan:
    """One pass of a tool: the box its cutting zone (or sensor head) sweeps, and its targets."""

    swept: Box
    targets: tuple[ToolTarget, ...]


@dataclass(frozen=True)
class ToolGeometry:
    """A tool's gross geometry [m]: shank length and the cutting zone beyond it."""

    shank_length_m: float
    zone_length_m: float  # along the tool axis, ending at the cutting point
    zone_width_m: float  # across the axis


def check_heading(heading: str) -> np.ndarray:
    """Return the unit axis of a heading name, or UnknownHeading.

    Args:
        heading: a heading name.

    Returns:
        Its unit axis in the site frame, shape (3,).

    Raises:
        UnknownHeading: `heading` is not one of HEADINGS.
    """
    if heading not in HEADINGS:
        raise UnknownHeading(heading, HEADINGS)
    return np.array(HEADINGS[heading])


def check_element(element_m: Element) -> Element:
    """Return the element if every size is positive, else RobotError.

    Args:
        element_m: the element's three sizes [m].

    Returns:
        `element_m`, unchanged.

    Raises:
        RobotError: not three sizes, or one of them not positive.
    """
    if len(element_m) != 3 or min(element_m) <= 0:
        raise RobotError(f"element sizes must be three positive lengths [m], got {element_m}")
    return element_m


def bands(lo: float, hi: float, width: float) -> list[tuple[float, float]]:
    """Split [lo, hi] into equal consecutive bands no wider than width (no thin slivers).

    Args:
        lo: the interval's start.
        hi: its end.
        width: the widest band allowed (positive).

    Returns:
        The bands as (start, end) pairs, at least one.
    """
    n = max(1, int(np.ceil((hi - lo) / width - 1e-9)))
    edges = np.linspace(lo, hi, n + 1)
    return [(float(edges[k]), float(edges[k + 1])) for k in range(n)]


def band_centre(band: tuple[float, float], lo: float, hi: float, width: float) -> float:
    """Where a tool `width` wide works `band`: its centre, kept so the tool stays in [lo, hi].

    Args:
        band: the band (start, end).
        lo: the volume's start along the axis.
        hi: its end.
        width: the tool's width.

    Returns:
        The tool's centre along the axis.
    """
    c = (band[0] + band[1]) / 2
    first, last = lo + width / 2, hi - width / 2
    if first > last:
        # Narrower than the tool: centred, it overhangs both sides equally (at lo + width / 2
        # it would stick out of hi by up to a whole tool width, into the soil beyond).
        return float(lo + hi) / 2
    return float(min(max(c, first), last))


def centres(lo: float, hi: float, width: float) -> list[float]:
    """Element centres along [lo, hi] for an element of the given width, ends included.

    Args:
        lo: the interval's start.
        hi: its end.
        width: the element's width (positive).

    Returns:
        The centres, evenly spaced, the first and last half a width inside (one, the middle,
        when the interval is no wider than the element).
    """
    if hi - lo <= width:
        return [float(lo + hi) / 2]
    n = int(np.ceil((hi - lo) / width - 1e-9))
    return [float(c) for c in np.linspace(lo + width / 2, hi - width / 2, n)]


def serpentine(plans: list[PassPlan]) -> list[PassPlan]:
    """The same passes with every other layer worked backwards, so each starts where one ended.

    A layer is a run of consecutive passes sweeping the same depth band. Worked forwards, each
    layer starts at the volume's first corner again, and the arm crosses the whole volume back
    between layers; reversed (its passes and each pass's targets), a layer starts where the one
    above it ended, one layer lower. Any order inside a layer removes the same soil.

    Args:
        plans: passes in working order, layer after layer from the top (`dig_passes`, down).

    Returns:
        The passes in serpentine order.
    """
    layers: list[list[PassPlan]] = []
    for plan in plans:
        band = (plan.swept.lo[2], plan.swept.hi[2])
        if layers and (layers[-1][0].swept.lo[2], layers[-1][0].swept.hi[2]) == band:
            layers[-1].append(plan)
        else:
            layers.append([plan])
    ordered: list[PassPlan] = []
    for k, layer in enumerate(layers):
        if k % 2 == 0:
            ordered.extend(layer)
        else:
            ordered.extend(PassPlan(p.swept, p.targets[::-1]) for p in reversed(layer))
    return ordered


def _swap_xy(v: tuple[float, float, float]) -> tuple[float, float, float]:
    return (v[1], v[0], v[2])


def transposed(plans: list[PassPlan]) -> list[PassPlan]:
    """The passes with the site's x and y exchanged (boxes, points, axes and slides).

    Planning a volume with x and y exchanged and exchanging the passes back works it in strips
    along its y side instead of its x side; for a tool working down, nothing else differs.

    Args:
        plans: passes planned for the exchanged volume.

    Returns:
        The passes in the site's own axes, in the same order.
    """
    out = []
    # every field given, as `dataclasses.replace` would give them, without its field walk
    # (a serpentine run transposes thousands of targets)
    for p in plans:
        s = p.swept
        box = Box(_swap_xy(s.lo), _swap_xy(s.hi), s.name, s.tolerance_m)
        targets = tuple(ToolTarget(_swap_xy(t.position_m), _swap_xy(t.axis),
                                   t.axis_tolerance_rad, _swap_xy(t.slide_m)) for t in p.targets)
        out.append(PassPlan(box, targets))
    return out
