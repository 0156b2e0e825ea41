"""SELP, the secondary excavator's local planner (paper section 4.2.2), in its six steps.

Given a completed working domain and the target, it returns the bounding excavations that take the
air knife from that domain's face to beyond the target, going around and beneath obstacles.
"""

from __future__ import annotations

from dataclasses import dataclass

from rex_bt.interface import Heading
from rex_bt.knowledge.site_frame import TargetFrame
from rex_bt.record.tally import Tally
from rex_bt.world.geometry import Cuboid


@dataclass(frozen=True)
class PathObject:
    """An obstacle in the path, in local coordinates, with its SELP sequence number."""

    names: tuple[str, ...]
    local: Cuboid
    sequence: int


@dataclass(frozen=True)
class BoundingExcavation:
    """One recommended excavation, back in site coordinates."""

    region: Cuboid
    kind: str  # "beneath" or "toward_target"
    heading: Heading
    obstacles: tuple[str, ...]


class LocalFrame:
    """Step 1: origin on the working domain's face toward the target; u toward it, w down."""

    def __init__(self, frame: TargetFrame, face_u0_m: float) -> None:
        self.frame = frame
        self.origin = face_u0_m
        self.sign = -frame.side  # +1 when the target lies toward +across

    def to_local(self, box: Cuboid) -> Cuboid:
        """Site -> local (u across toward target, v along, w depth below the surface)."""
        a, c = self.frame.along, self.frame.across
        u = sorted(((box.lo[c] - self.origin) * self.sign, (box.hi[c] - self.origin) * self.sign))
        return Cuboid((u[0], box.lo[a], -box.hi[2]), (u[1], box.hi[a], -box.lo[2]))

    def to_site(self, box: Cuboid) -> Cuboid:
        """Local -> site."""
        c_ends = sorted((self.origin + box.lo[0] * self.sign, self.origin + box.hi[0] * self.sign))
        return self.frame.box(
            (box.lo[1], box.hi[1]), (c_ends[0], c_ends[1]), (-box.hi[2], -box.lo[2])
        )


def plan_secondary(
    frame: TargetFrame,
    working: Cuboid,
    floor_z_m: float,
    bottom_z_m: float,
    beyond_m: float,
    merge_m: float,
    obstacles: dict[str, Cuboid],
    tally: Tally,
) -> list[BoundingExcavation]:
    """SELP for one working domain: bounding excavations toward and past the target."""
    # Step 1: local frame at the working domain's face toward the target.
    c_lo, c_hi = frame.across_range(working)
    face = c_hi if frame.side < 0 else c_lo
    local = LocalFrame(frame, face)
    # Step 2: everything in local coordinates.
    work_l = local.to_local(working)
    u_end = abs(frame.beyond(beyond_m) - face)
    a_lo, a_hi = frame.along_range(working)
    domain_l = Cuboid((work_l.lo[0], a_lo, -floor_z_m), (u_end, a_hi, -bottom_z_m))
    objs_l = {n: local.to_local(b) for n, b in sorted(obstacles.items())}
    # Step 3: objects in the path, merged when too close, numbered along the path.
    in_path = [(n, b) for n, b in objs_l.items() if tally.hits(b, domain_l)]
    path = _merge_and_number(in_path, merge_m, tally)
    # Step 4: ascending sequence order.
    path.sort(key=lambda p: p.sequence)
    # Step 5: bounding excavations: beneath the working domain, then slab by slab toward the target.
    candidates: list[tuple[Cuboid, str, Heading, tuple[str, ...]]] = []
    beneath = Cuboid((work_l.lo[0], a_lo, work_l.hi[2]), (work_l.hi[0], a_hi, -bottom_z_m))
    candidates.append((beneath, "beneath", "down", _names_in(path, beneath, tally)))
    u0 = work_l.hi[0]
    cuts = sorted({p.local.hi[0] for p in path if u0 < p.local.hi[0] < u_end})
    for u1 in [*cuts, u_end]:
        slab = Cuboid((u0, a_lo, -floor_z_m), (u1, a_hi, -bottom_z_m))
        candidates.append(
            (slab, "toward_target", frame.toward_target_heading, _names_in(path, slab, tally))
        )
        u0 = u1
    # Step 6: back to site coordinates, degenerate volumes dropped.
    out: list[BoundingExcavation] = []
    for box_l, kind, heading, names in candidates:
        if box_l.is_degenerate(1e-3):
            continue
        out.append(BoundingExcavation(local.to_site(box_l), kind, heading, names))
    return out


def _merge_and_number(
    objs: list[tuple[str, Cuboid]], merge_m: float, tally: Tally
) -> list[PathObject]:
    """Combine obstacles closer than `merge_m` into one; number them by distance along the path."""
    groups: list[tuple[tuple[str, ...], Cuboid]] = [((n,), b) for n, b in objs]
    merged = True
    while merged:
        merged = False
        for i in range(len(groups)):
            for j in range(i + 1, len(groups)):
                tally.clips += 1
                if groups[i][1].distance_to(groups[j][1]) < merge_m:
                    names = groups[i][0] + groups[j][0]
                    a, b = groups[i][1], groups[j][1]
                    hull = Cuboid(
                        (min(a.lo[0], b.lo[0]), min(a.lo[1], b.lo[1]), min(a.lo[2], b.lo[2])),
                        (max(a.hi[0], b.hi[0]), max(a.hi[1], b.hi[1]), max(a.hi[2], b.hi[2])),
                    )
                    groups[i] = (names, hull)
                    del groups[j]
                    merged = True
                    break
            if merged:
                break
    ordered = sorted(groups, key=lambda g: (g[1].lo[0], g[1].lo[2], g[0]))
    return [PathObject(names, box, k + 1) for k, (names, box) in enumerate(ordered)]


def _names_in(path: list[PathObject], region: Cuboid, tally: Tally) -> tuple[str, ...]:
    """Names of the path objects that lie in `region`."""
    return tuple(n for p in path if tally.hits(p.local, region) for n in p.names)
