"""A movable truck in a world file: where it may park and what a move costs (issue 24).

`truck: {movable: true, region: {x: [lo, hi], y: [lo, hi]}, move_time: 10 min}`, the region's
lengths in the file's unit when bare (a list of such rectangles is one region). The base's
place (`x`, `y`) may be anywhere the fixed truck may; the region says where it may go next.
A region over the site, or farther from it than any reach, is refused at load in one line.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

from rex_bt.world.input_limits import MAX_OFF_SITE_M, arm_reach_bound_m, check_range
from rex_bt.world.scenario_types import Site, Truck
from rex_bt.world.schema_check import Section, convert_value, describe_value
from rex_bt.world.units import format_length, parse_duration

TRUCK_KEYS = ("x", "y", "yaw", "movable", "region", "move_time", "move_time_s")
DEFAULT_MOVE_TIME_S = 600.0  # stow, drive a few metres, level the outriggers, re-register [s]
MAX_MOVE_TIME_S = 4 * 3600.0
Rect = tuple[float, float, float, float]  # x_lo, x_hi, y_lo, y_hi [m]


def parse_park(sec: Section, site: Site, truck: Truck) -> Truck:
    """The truck with its `movable`, `region` and move time read from `sec` (the `truck:` map).

    Raises:
        WorldFileError: a movable truck without a region; a region that is no rectangle, lies
            over the site or lies beyond every reach of it; a move time out of range.
    """
    if not sec.boolean("movable", False):
        return truck
    if not sec.has("region"):
        raise sec.doc.error(sec.sub_path("region"), "the region a movable truck may park in, "
                            "e.g. {x: [-60, -30], y: [0, 60]}", "no such key")
    raw = sec.raw("region")
    items = raw if isinstance(raw, list) and raw else [raw]
    path = sec.sub_path("region")
    rects = tuple(_rect(sec, path if len(items) == 1 and not isinstance(raw, list)
                        else f"{path}[{i}]", item, site) for i, item in enumerate(items))
    return replace(truck, movable=True, park_regions=rects, move_time_s=_move_time(sec))


def _move_time(sec: Section) -> float:
    if sec.has("move_time") and sec.has("move_time_s"):
        raise sec.doc.error(sec.sub_path("move_time_s"), "move_time or move_time_s, not both",
                            "both")
    if sec.has("move_time_s"):
        field = sec.sub_path("move_time_s")
        value = sec.raw("move_time_s")
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise sec.doc.error(field, "a number of seconds", describe_value(value))
        seconds = float(value)
    else:
        field = sec.sub_path("move_time")
        seconds = sec.convert("move_time", parse_duration, DEFAULT_MOVE_TIME_S)
    if not math.isfinite(seconds):
        raise sec.doc.error(field, "a finite duration", f"{seconds:g} s")
    return check_range(sec.doc, field, seconds, 0.0, MAX_MOVE_TIME_S, "s")


def _rect(sec: Section, path: str, value: Any, site: Site) -> Rect:
    """One rectangle of the region, checked against the site."""
    doc, unit = sec.doc, sec.doc.default_unit
    box = Section.of(doc, path, value, ("x", "y"), ())
    spans = []
    for key in ("x", "y"):
        span = box.raw(key)
        field = box.sub_path(key)
        if not isinstance(span, list) or len(span) != 2:
            raise doc.error(field, "a range [min, max] of two lengths", describe_value(span))
        lo, hi = (convert_value(doc, f"{field}[{i}]", v, sec.doc_length)
                  for i, v in enumerate(span))
        if not (math.isfinite(lo) and math.isfinite(hi)) or lo > hi:
            raise doc.error(field, "min <= max", f"[{format_length(lo, unit)}, "
                            f"{format_length(hi, unit)}]")
        spans.append((lo, hi))
    (x0, x1), (y0, y1) = spans
    if x0 < site.length_x_m and x1 > 0.0 and y0 < site.width_y_m and y1 > 0.0:
        raise doc.error(path, "a park region off the site's footprint (the truck parks beside "
                        "the site, never over it)", "a region over the site")
    gap_m = _gap(spans, site)
    reach_m = arm_reach_bound_m()
    if gap_m > min(MAX_OFF_SITE_M, reach_m or MAX_OFF_SITE_M):
        raise doc.error(path, f"a park region within the arm's reach of the site "
                        f"({format_length(reach_m, unit)})",
                        f"a region {format_length(gap_m, unit)} from the site")
    return x0, x1, y0, y1


def _gap(spans: list[tuple[float, float]], site: Site) -> float:
    """How far [m] the rectangle `spans` lies from the site's footprint (0 when touching)."""
    (x0, x1), (y0, y1) = spans
    dx = max(0.0, x0 - site.length_x_m, -x1)
    dy = max(0.0, y0 - site.width_y_m, -y1)
    return math.hypot(dx, dy)
