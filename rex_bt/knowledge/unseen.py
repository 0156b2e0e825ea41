"""What the scans cannot promise (issue 13): the slit, map records not seen, looks that count.

A scan that reports nothing is not proof of nothing: radar misses a plastic line in three
surveys of ten and a cable in four, whatever the range, and sees little in wet clay. So the
keyhole knowledge, before the auger digs, lets the air knife (which may touch a line without
harm) cut a *slit* along the trench's middle down to the auger's floor: every line crossing
the trench is uncovered there (PAS 128's slit trench, a QL-A verification) and believed to run
on across the whole site, so the auger keeps its zone from it. A map record the scans did not
see stays a possible obstruction until enough empty looks from different heights, each close
enough to be trusted, have covered its ground (`map.clear_after_empty_looks`).
"""

from __future__ import annotations

from dataclasses import dataclass

from rex_bt.knowledge.decisions import SLIT_RULE, Decision
from rex_bt.knowledge.fallbacks import FALLBACK, SCAN_CLOSE_STANDOFF_M
from rex_bt.knowledge.rule_sections import MapRules
from rex_bt.knowledge.site_frame import TargetFrame
from rex_bt.world.geometry import Cuboid
from rex_bt.world.units import m_to_in
from rex_bt.world_model.model import WorldModel
from rex_bt.world_model.objects import AS_MAPPED

__all__ = ["SLIT_RULE", "LookRules", "count_last_scan", "deeper_rescan", "empty_looks",
           "extend_crossings", "slit_decision"]

WALL_TOUCH_M = 0.03  # an uncovered object this close to both slit walls runs through them [m]
MIN_SLIT_M = 0.05  # a slit shallower than this is not worth a tool change [m]


def _in(length_m: float) -> str:
    return f"{m_to_in(length_m):.0f} in"


def slit_decision(model: WorldModel, frame: TargetFrame, along: tuple[float, float],
                  width_m: float, bottom_z_m: float, tool: str = "air knife") -> Decision | None:
    """The non-destructive tool's slit along the trench's middle, down to `bottom_z_m`.

    `tool` is the tool's label, as the listing names it.
    """
    target = model.target
    if target is None:
        return None
    top = model.floor_z_m()
    if top - bottom_z_m < MIN_SLIT_M:
        return None
    lo, hi = frame.across_range(target.bounds)
    centre = (lo + hi) / 2
    s_lo, s_hi = frame.across_range(model.site)
    centre = min(max(centre, s_lo + width_m / 2), s_hi - width_m / 2)
    across = (centre - width_m / 2, centre + width_m / 2)
    why = (f"{tool} a slit {_in(width_m)} wide along the trench's middle, {_in(along[0])} "
           f"to {_in(along[1])} along {frame.along_name}, {_in(abs(top))} to "
           f"{_in(-bottom_z_m)} deep, before the auger: a line the scans missed that crosses "
           "the trench is uncovered here, not struck")
    return Decision("secondary", "slit", SLIT_RULE, why,
                    frame.box(along, across, (bottom_z_m, top)), "down")


def extend_crossings(model: WorldModel, frame: TargetFrame, slit: Cuboid) -> list[str]:
    """Uncovered objects that fill the slit's width run on across the site: extend them.

    The slit shows only a stub of a crossing line; the auger must keep clear of all of it.
    """
    s_lo, s_hi = frame.across_range(slit)
    site_lo, site_hi = frame.across_range(model.site)
    out = []
    for name, obj in sorted(model.objects.items()):
        if name == model.target_name or obj.status != "exposed" or not obj.bounds.overlaps(
                slit.inflated(WALL_TOUCH_M)):
            continue
        lo, hi = frame.across_range(obj.bounds)
        if lo > s_lo + WALL_TOUCH_M or hi < s_hi - WALL_TOUCH_M or (lo, hi) == (site_lo, site_hi):
            continue
        grown = obj.bounds.with_face(frame.across, 0, site_lo).with_face(frame.across, 1, site_hi)
        model.extend(name, grown)
        out.append(name)
    return out


@dataclass(frozen=True)
class LookRules:
    """When an empty scan counts against a map record [m]."""

    trusted_range_m: float  # a look counts only from this close to the record's top
    clear_after: int  # this many empty looks from different heights clear a record (0: never)


def count_last_scan(model: WorldModel, rules: MapRules, standoff_m: float,
                    looks: dict[str, tuple[float, ...]]) -> list[str]:
    """`empty_looks` for the scan just completed, from the height its array swept at."""
    scans = model.completed("scan")
    if not scans or rules.trusted_range_m <= 0.0:
        return []
    scan = scans[-1]
    if scan.rule == FALLBACK + "scan_closer":
        standoff_m = SCAN_CLOSE_STANDOFF_M
    return empty_looks(model, scan.region, scan.region.hi[2] + standoff_m,
                       LookRules(rules.trusted_range_m, rules.clear_after_looks), looks)


def empty_looks(model: WorldModel, scan: Cuboid, sensor_z_m: float, rules: LookRules,
                looks: dict[str, tuple[float, ...]]) -> list[str]:
    """Count this scan against the map records it covered and did not see; notes for the listing.

    A record counts when the scan's footprint covers its envelope inside the site and the
    envelope's top lies within the trusted range below the sensor. The record is cleared after
    `clear_after` such looks, each from a different height (the same look twice is one look).
    """
    notes = []
    for name, obj in sorted(model.objects.items()):
        if obj.source != "map" or obj.status != "suspected" or name == model.target_name:
            continue
        place = obj.envelope.intersection(model.site)
        if place is None or not all(scan.lo[i] <= place.lo[i] + 1e-6
                                    and place.hi[i] - 1e-6 <= scan.hi[i] for i in (0, 1)):
            continue
        range_m = sensor_z_m - place.hi[2]
        if range_m < 0.0 or range_m > rules.trusted_range_m:
            continue
        before = looks.get(name, ())
        heights = tuple(sorted({*before, round(sensor_z_m, 3)}))
        if heights == before:
            continue  # the same look again (a scan from the same height repeats itself)
        looks[name] = heights
        drawn = "where it was drawn" if name.endswith(AS_MAPPED) else "where the map draws it"
        seen = f"{len(heights)} look(s), the last from {_in(range_m)} above it"
        if 0 < rules.clear_after <= len(heights):
            del model.objects[name]
            notes.append(f"map and scan disagree: {name} not seen {drawn} by {seen}; "
                         "believed absent")
        elif not before and not name.endswith(AS_MAPPED):
            notes.append(f"map and scan disagree: {name} not seen {drawn} ({seen}); believed "
                         f"possible there, {_in(obj.uncertainty_m)} about the record, and kept "
                         "clear of the auger")
    return notes


def deeper_rescan(model: WorldModel, head_m: tuple[float, float], wall_margin_m: float,
                  step_m: float) -> tuple[Decision | None, str]:
    """A scan from the deepest trench floor once it lies `step_m` below the last scan's floor.

    Closer, every sensor has a new chance at what lies beneath, and the soil between is no
    longer in the way. The scanner's head must fit the floor with its housing off the walls.
    Returns the decision, or None and why not (empty when the floor is not deep enough yet).
    """
    scans = model.completed("scan")
    floors = [d.region for d in model.completed("primary") if d.name.startswith("trench")]
    if not scans or not floors or model.target is None:
        return None, ""
    floor = min(floors, key=lambda r: (r.lo[2], -r.volume))
    last_z = scans[-1].region.hi[2]
    if last_z - floor.lo[2] < step_m:
        return None, ""
    if floor.size[0] < head_m[0] + 2 * wall_margin_m or floor.size[1] < head_m[1] + 2 * (
            wall_margin_m):
        return None, (f"no rescan from {_in(-floor.lo[2])} down: the scanner head "
                      f"({_in(head_m[0])} x {_in(head_m[1])}) does not fit the "
                      f"{_in(min(floor.size[0], floor.size[1]))} trench; the slit and the air "
                      "knife stand in for it")
    domain = floor.inflated(-wall_margin_m).with_face(2, 0, floor.lo[2] - 0.001)
    domain = domain.with_face(2, 1, floor.lo[2])
    why = (f"scan again from the trench floor {_in(-floor.lo[2])} down, "
           f"{_in(last_z - floor.lo[2])} below the last scan: closer, the sensors have a new "
           "chance at what lies beneath")
    return Decision("scan", "trench floor", "keyhole::rescan_deeper", why, domain, "down"), ""
