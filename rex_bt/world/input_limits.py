"""The stated limits of a world, checked when it is loaded, before anything is allocated.

A world must keep its soil grid, its element count and its truck placement within what the
simulator and the arm can work with; each check raises one `WorldFileError` naming the limit, what
the file asks for and how to come within it. The limits keep a run's memory well under 1 GB:
the soil grid costs about 20 bytes a cell while a run works (two arrays and a few masks), and
each element of a plan becomes a few command records.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from functools import cache
from pathlib import Path

from rex_bt.world.geometry import Cuboid
from rex_bt.world.scenario_types import ExcavatorSpec, Site, Tools, Truck
from rex_bt.world.schema_check import Doc
from rex_bt.world.units import format_count, format_length

MAX_SOIL_CELLS = 20_000_000  # 2.0e7 cells: a 5 ft site at 1 in has 2.2e5; 20 ft at 1 in, 1.4e7
MAX_ELEMENTS = 200_000  # per tool: site volume / element volume (a plan's most commands)
_ROOT = Path(__file__).resolve().parents[2]
# the repository's urdf/ (a checkout or an editable install), else the copy a wheel carries in
# robot/urdf (as robot.model finds it; importing robot.model here would load Pinocchio to validate)
_URDF = next((p for p in (_ROOT / "urdf" / "rex_arm.urdf",
                          _ROOT / "robot" / "urdf" / "rex_arm.urdf") if p.is_file()),
             _ROOT / "urdf" / "rex_arm.urdf")
TRUCK_LINKS = ("base_link", "tool_rack")  # the links fixed to the truck (robot.model)
# The physical range of a tool's numbers (issue 22: 1e-300 m3/s or a 1e300 s tool change spun
# the run to its tick limit). An air knife removes about 5e-4 m3/s, an auger 3e-3, a large
# bucket ladder well under 1; a sweep of 1 mm/s to 10 m/s; a tool change within an hour.
RATE_RANGE_M3_S = (1e-5, 1.0)
SWEEP_SPEED_RANGE_M_S = (1e-3, 10.0)
MAX_TOOL_CHANGE_S = 3600.0
# 100 ft: the arm reaches a few metres, so a truck, or the end of a pipe, farther from the site
# is of another site (a pipe to -1e308 ft overflowed the soil grid's indices)
MAX_OFF_SITE_M = 30.48
# A site of at most 1000 ft a side (one truck placement works a few metres; a 1e300 m site
# overflowed the soil grid's cell volume) and a tool's element of at most 10 ft a side.
MAX_SITE_M = 304.8
MAX_ELEMENT_M = 3.048


def check_length_at_most(doc: Doc, field: str, length_m: float, most_m: float,
                         what: str) -> float:
    """Return `length_m`, or refuse one above `most_m`, saying so in the file's unit."""
    if length_m > most_m:
        unit = doc.default_unit
        raise doc.error(field, f"{what} of at most {format_length(most_m, unit)}",
                        format_length(length_m, unit))
    return length_m


def check_range(doc: Doc, field: str, value: float, lo: float, hi: float, unit: str) -> float:
    """Return `value`, or refuse one outside [lo, hi] (in `unit`, SI) naming the range."""
    if not lo <= value <= hi:
        raise doc.error(field, f"a value from {lo:g} to {hi:g} {unit}", f"{value:g} {unit}")
    return value


def check_truck_near(doc: Doc, site: Site, truck: Truck) -> None:
    """Refuse a truck parked more than MAX_OFF_SITE_M from the site's footprint."""
    off_m = max(-truck.x_m, truck.x_m - site.length_x_m, -truck.y_m, truck.y_m - site.width_y_m)
    if off_m > MAX_OFF_SITE_M:
        unit = doc.default_unit
        raise doc.error("truck", f"a truck within {format_length(MAX_OFF_SITE_M, unit)} of the "
                        "site", f"x = {format_length(truck.x_m, unit)}, "
                        f"y = {format_length(truck.y_m, unit)}")


def check_near_site(doc: Doc, field: str, box: Cuboid, site: Site) -> None:
    """Refuse an object or record reaching more than MAX_OFF_SITE_M outside the site."""
    bounds = site.bounds
    off_m = max(max(bounds.lo[i] - box.lo[i], box.hi[i] - bounds.hi[i]) for i in range(3))
    if off_m > MAX_OFF_SITE_M:
        unit = doc.default_unit
        raise doc.error(field, f"an extent reaching at most {format_length(MAX_OFF_SITE_M, unit)}"
                        " outside the site", f"{format_length(off_m, unit)} outside it")


def _site_text(site: Site, unit: str | None) -> str:
    return " x ".join(format_length(v, unit) for v in (site.length_x_m, site.width_y_m,
                                                        site.depth_m))


def soil_cells(site: Site, resolution_m: float) -> float:
    """Return the number of cells of the soil grid (as the simulator's SoilGrid shapes it)."""
    cells = 1.0
    for size_m in (site.length_x_m, site.width_y_m, site.depth_m):
        ratio = size_m / resolution_m  # may overflow to inf (1e308 m / 1e-300 m): then refused
        cells *= max(1.0, math.floor(round(ratio, 6))) if math.isfinite(ratio) else math.inf
    return cells


def check_soil_grid(doc: Doc, site: Site, resolution_m: float) -> None:
    """Refuse a soil grid of more than MAX_SOIL_CELLS cells."""
    cells = soil_cells(site, resolution_m)
    if cells > MAX_SOIL_CELLS:
        unit = doc.default_unit
        raise doc.error(
            "soil_resolution", f"a soil grid of at most {format_count(MAX_SOIL_CELLS)} cells (use "
            "a coarser grid or a smaller site)", f"{format_count(cells)} cells (grid "
            f"{format_length(resolution_m, unit)} on a {_site_text(site, unit)} site)",
        )


def element_count(site: Site, spec: ExcavatorSpec) -> float:
    """Return how many of the tool's elements fill the site (the most commands a plan holds)."""
    return (site.length_x_m * site.width_y_m * site.depth_m
            / (spec.reach_x_m * spec.reach_y_m * spec.reach_z_m))


def check_elements(doc: Doc, site: Site, tools: Tools) -> None:
    """Refuse a tool whose element is so small that the site holds more than MAX_ELEMENTS."""
    unit = doc.default_unit
    for key, spec in tools.excavators().items():
        count = element_count(site, spec)
        if count > MAX_ELEMENTS:
            reach = " x ".join(format_length(v, unit)
                               for v in (spec.reach_x_m, spec.reach_y_m, spec.reach_z_m))
            raise doc.error(
                f"tools.{key}.reach", "an element whose site holds at most "
                f"{format_count(MAX_ELEMENTS)} of them (use a larger element or a smaller site)",
                f"{format_count(count)} elements of {reach} in a {_site_text(site, unit)} site",
            )


@cache
def truck_boxes() -> tuple[tuple[tuple[float, float], tuple[float, float]], ...]:
    """Return the (centre xy, size xy) of each box fixed to the truck, in the base frame [m]."""
    if not _URDF.is_file():
        return ()
    root = ET.parse(_URDF).getroot()
    boxes = []
    for link in root.findall("link"):
        if link.get("name") not in TRUCK_LINKS:
            continue
        for col in link.findall("collision"):
            box, origin = col.find("geometry/box"), col.find("origin")
            if box is None:
                continue
            sx, sy, _ = (float(v) for v in box.get("size", "0 0 0").split())
            cx, cy, _ = (float(v) for v in (origin.get("xyz", "0 0 0") if origin is not None
                                            else "0 0 0").split())
            boxes.append(((cx, cy), (sx, sy)))
    return tuple(boxes)


def _corners(truck: Truck, centre: tuple[float, float],
             size: tuple[float, float]) -> list[tuple[float, float]]:
    c, s = math.cos(truck.yaw_rad), math.sin(truck.yaw_rad)
    out = []
    for dx, dy in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
        bx, by = centre[0] + dx * size[0] / 2, centre[1] + dy * size[1] / 2
        out.append((truck.x_m + c * bx - s * by, truck.y_m + s * bx + c * by))
    return out


def _gap_to_rect(corners: list[tuple[float, float]], lx: float, wy: float) -> float:
    """Return the gap [m] between a convex quadrilateral and the rectangle [0,lx]x[0,wy].

    0 if they touch or overlap; separating axes: the two rectangles' own edge normals.
    """
    rect = [(0.0, 0.0), (lx, 0.0), (lx, wy), (0.0, wy)]
    axes = [(1.0, 0.0), (0.0, 1.0)]
    for i in range(2):
        ex, ey = (corners[i + 1][0] - corners[i][0], corners[i + 1][1] - corners[i][1])
        norm = math.hypot(ex, ey) or 1.0
        axes.append((-ey / norm, ex / norm))
    gap = 0.0
    for ax, ay in axes:
        a = [ax * x + ay * y for x, y in corners]
        b = [ax * x + ay * y for x, y in rect]
        gap = max(gap, min(a) - max(b), min(b) - max(a))
    return max(gap, 0.0)


def check_truck(doc: Doc, site: Site, tools: Tools, truck: Truck) -> None:
    """Refuse a truck whose body (base, rack) comes closer to the site than half the scanner head.

    The head must be able to sweep the site's edge without meeting the truck.
    """
    need_m = max(tools.scanner.head_x_m, tools.scanner.head_y_m) / 2
    unit = doc.default_unit
    for centre, size in truck_boxes():
        gap_m = _gap_to_rect(_corners(truck, centre, size), site.length_x_m, site.width_y_m)
        if gap_m < need_m - 1e-9:
            found = ("a truck body over the site" if gap_m <= 0.0 else
                     f"a truck body {format_length(gap_m, unit)} from the site")
            raise doc.error(
                "truck", f"the truck's body (arm base {size[0]:g} x {size[1]:g} m) parked at least "
                f"{format_length(need_m, unit)} off the site (half the scanner head, so that the "
                "head can sweep the site's edge)", f"{found} (x = {format_length(truck.x_m, unit)}"
                f", y = {format_length(truck.y_m, unit)})",
            )


@cache
def arm_reach_bound_m() -> float:
    """A bound on how far [m] any tool point reaches horizontally from the arm's slew axis.

    The joint offsets from the slew down to each tool's tip, plus every prismatic joint's
    travel, summed along the chain (read from the URDF, not Pinocchio): a region of parking
    places farther than this from the site serves no part of it. 0 without the URDF.
    """
    if not _URDF.is_file():
        return 0.0
    parent: dict[str, tuple[str, float]] = {}  # child link -> (parent link, the joint's length)
    for joint in ET.parse(_URDF).getroot().findall("joint"):
        p, c, origin = joint.find("parent"), joint.find("child"), joint.find("origin")
        if p is None or c is None:
            continue
        xyz = [float(v) for v in (origin.get("xyz", "0 0 0") if origin is not None
                                  else "0 0 0").split()]
        length = math.hypot(xyz[0], xyz[1], xyz[2]) if joint.get("name") != "slew" else 0.0
        limit = joint.find("limit")
        if joint.get("type") == "prismatic" and limit is not None:
            length += float(limit.get("upper", "0"))
        parent[c.get("link", "")] = (p.get("link", ""), length)
    best = 0.0
    for link in parent:
        total, at = 0.0, link
        while at in parent and at != "base_link":
            at, step = parent[at]
            total += step
        best = max(best, total)
    return best


def truck_clear_of_site(site: Site, tools: Tools, truck: Truck) -> bool:
    """Tell whether the truck's body keeps half the scanner head off the site (`check_truck`)."""
    need_m = max(tools.scanner.head_x_m, tools.scanner.head_y_m) / 2
    return all(_gap_to_rect(_corners(truck, c, s), site.length_x_m, site.width_y_m)
               >= need_m - 1e-9 for c, s in truck_boxes())
