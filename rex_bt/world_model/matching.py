"""How a detection is matched to what the model knows: overlap, likeness, hulls, views."""

from __future__ import annotations

from dataclasses import replace

from rex_bt.interface import Detection, Observation
from rex_bt.world.geometry import Cuboid
from rex_bt.world_model.identity import (
    LOOKALIKE,
    PIPE_ASPECT,
)
from rex_bt.world_model.identity import long_axis as _long_axis
from rex_bt.world_model.objects import KnownObject


def merged_view(old: Observation | None, new: Observation) -> Observation:
    """The newest close view, its bare spans joined with the older view's."""
    if old is None:
        return new
    spans = sorted({*old.bare_m, *new.bare_m})
    joined: list[tuple[float, float]] = []
    for a, b in spans:
        if joined and a <= joined[-1][1] + 1e-9:
            joined[-1] = (joined[-1][0], max(joined[-1][1], b))
        else:
            joined.append((a, b))
    return replace(new, bare_m=tuple(joined))


def views_agree(a: Observation, b: Observation) -> bool:
    """Two close views of one object: the same class (or look-alikes), section and axis."""
    if a.axis != b.axis:
        return False
    if a.material != b.material and LOOKALIKE.get(a.material) != b.material:
        return False
    slack = 3.0 * max(a.sigma_m, b.sigma_m) + 0.0127
    return all(abs(x - y) <= slack for x, y in zip(a.section_m, b.section_m, strict=True))


def displaced_from_map(record: KnownObject, det: Detection, search_m: float,
                       site: Cuboid | None = None) -> bool:
    """Tell whether `det` is `record` found away from where an unconfirmed map drew it.

    Only a map record nothing has confirmed yet, and only from a scan whose footprint spanned
    the record's mapped place across its line, as far as that place lies inside the `site`
    (so the scan looked there and did not see it where drawn; a map may draw a line beyond
    the site's edge). The detection lies outside the record's envelope but within `search_m`
    of it, and is the same kind of thing: a pipe along the same axis with a similar
    cross-section; not ferrous exactly when the map's material is not, and for a ferrous
    record ferrous or unknown (a magnetometer that missed the pipe says nothing).
    """
    if search_m <= 0.0 or record.source != "map" or record.status != "suspected":
        return False
    if det.scanned is None or (det.ferrous != record.ferrous and not (
            record.ferrous and det.ferrous is None)):
        return False
    probe = det.bounds.inflated(det.uncertainty_m)
    if overlap_match(det, record) is not None or collinear(probe, record):
        return False  # found where drawn, or on its line: the map was right
    if axis_gap_m(det.bounds, record.bounds) > search_m:
        return False
    axis = _long_axis(record.bounds)
    if axis is None or _long_axis(det.bounds) not in (axis, None):
        return False
    across = 1 - axis if axis < 2 else None  # a vertical pipe has no plan line to span
    looked = det.scanned
    if across is None:
        return False
    # as long as the record's stretch under the scan, give or take half: no clutter blob
    drawn = record.bounds.intersection(looked)
    if drawn is not None and det.bounds.size[axis] < 0.5 * drawn.size[axis]:
        return False
    lo, hi = record.bounds.lo[across], record.bounds.hi[across]
    if site is not None:  # only the part of the mapped place inside the site can be looked at
        lo = min(max(lo, site.lo[across]), site.hi[across])
        hi = min(max(hi, site.lo[across]), site.hi[across])
    if not looked.lo[across] <= lo + 1e-9 or not hi - 1e-9 <= looked.hi[across]:
        return False
    others = [i for i in range(3) if i != axis]
    slack = det.uncertainty_m + record.uncertainty_m + 0.025
    return all(abs(det.bounds.size[i] - record.bounds.size[i]) <= slack for i in others)


def overlap_match(det: Detection, obj: KnownObject) -> Cuboid | None:
    """Where `det` and `obj` share space, when one's bounds lie in the other's envelope."""
    probe = det.bounds.inflated(det.uncertainty_m)
    common = probe.intersection(obj.envelope)
    if common is not None and (probe.overlaps(obj.bounds) or det.bounds.overlaps(obj.envelope)):
        return common
    return None


def alike(det: Detection, obj: KnownObject) -> bool:
    """Whether a scan's detection could be of the pipe (or block) `obj` it overlaps.

    A pipe the scan passed over shows at least half as long as its stretch under the scan; a
    rock or a clutter echo lying over the pipe's place does not. A tool's view may be a stub.
    """
    axis = _long_axis(obj.bounds)
    if det.scanned is None or axis is None:
        return True
    drawn = obj.bounds.intersection(det.scanned)
    return drawn is None or det.bounds.size[axis] >= 0.5 * drawn.size[axis]


def axis_gap_m(a: Cuboid, b: Cuboid) -> float:
    """Distance between two boxes' centres across the longer box's axis [m]."""
    axis = max(range(3), key=lambda i: max(a.size[i], b.size[i]))
    return max(abs(a.center[i] - b.center[i]) for i in range(3) if i != axis)


def collinear(probe: Cuboid, obj: KnownObject) -> bool:
    """True when `probe` lies on the line of pipe `obj` (a pipeline is continuous).

    Its cross-section (grown by its own uncertainty) meets the pipe's, anywhere along the axis.
    """
    axis = max(range(3), key=lambda i: obj.bounds.size[i])
    others = [i for i in range(3) if i != axis]
    if obj.bounds.size[axis] < PIPE_ASPECT * max(obj.bounds.size[i] for i in others):
        return False
    b = obj.bounds  # the cross-sections themselves must meet, not just the two envelopes
    return all(probe.lo[i] < b.hi[i] and b.lo[i] < probe.hi[i] for i in others) and (
        probe.size[axis] >= PIPE_ASPECT * max(probe.size[i] for i in others)
        or probe.size[axis] >= max(obj.bounds.size[i] for i in others)
    )


def hull(a: Cuboid, b: Cuboid) -> Cuboid:
    """The smallest cuboid holding both."""
    return Cuboid(
        (min(a.lo[0], b.lo[0]), min(a.lo[1], b.lo[1]), min(a.lo[2], b.lo[2])),
        (max(a.hi[0], b.hi[0]), max(a.hi[1], b.hi[1]), max(a.hi[2], b.hi[2])),
    )


def hull_along_long_axis(primary: Cuboid, other: Cuboid) -> Cuboid:
    """`primary`'s cross-section, stretched along the pipe's axis to cover `other` too.

    The axis is the longer box's: a short close-up view of a long pipe must not turn it.
    """
    longer = primary if max(primary.size) >= max(other.size) else other
    axis = max(range(3), key=lambda i: longer.size[i])
    lo, hi = list(primary.lo), list(primary.hi)
    lo[axis] = min(lo[axis], other.lo[axis])
    hi[axis] = max(hi[axis], other.hi[axis])
    return Cuboid((lo[0], lo[1], lo[2]), (hi[0], hi[1], hi[2]))
