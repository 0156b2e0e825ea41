"""Clearance: coal signed distances from the arm and mounted tool to buried boxes, soil and itself.

Three rules, checked per configuration: every moving geometry keeps each buried box's tolerance;
the arm and the tool's shank stay in free space (above z = 0 or inside a caller's free box), only
the cutting zone may enter soil; the tool touches neither the truck nor the boom, stick and
telescope. Soil is represented as boxes: a slab around the site minus the free boxes. An AABB
bound culls pairs before the exact coal query, so a path of many samples stays cheap.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache
from typing import Any, Literal

import coal
import numpy as np

from robot.model import ARM_LINKS, TOOL_LINKS, TRUCK_LINKS, RexArm

Vec3 = tuple[float, float, float]
SOIL_SLACK_M = 0.01  # shank may graze soil this deep: it abuts the cutting zone that is cutting
SOIL_APRON_M = 10.0  # how far beyond the site the soil slab extends (all of it is soil)
SELF_TOOL_LINKS = ("turret", "boom", "stick", "telescope")
SELF_TRUCK_LINKS = ("stick", "telescope", "wrist_pitch_link", "wrist_yaw_link", "flange")


@dataclass(frozen=True)
class Box:
    """An axis-aligned box in the site frame [m], with the clearance its rule requires."""

    lo: Vec3
    hi: Vec3
    name: str = ""
    tolerance_m: float = 0.0

    @property
    def centre(self) -> np.ndarray:
        """Centre point [m]."""
        return (np.asarray(self.lo) + np.asarray(self.hi)) / 2

    @property
    def size(self) -> np.ndarray:
        """Full side lengths [m]."""
        return np.asarray(self.hi) - np.asarray(self.lo)

    @property
    def volume_m3(self) -> float:
        """Volume [m^3] (0 for an empty box)."""
        return float(np.prod(np.clip(self.size, 0.0, None)))


def subtract(a: Box, b: Box) -> list[Box]:
    """Subtract b from a, giving up to six disjoint boxes (slabs along x, then y, then z)."""
    alo, ahi = list(a.lo), list(a.hi)
    blo = [max(alo[i], b.lo[i]) for i in range(3)]
    bhi = [min(ahi[i], b.hi[i]) for i in range(3)]
    if any(blo[i] >= bhi[i] for i in range(3)):
        return [a]
    out: list[Box] = []
    lo, hi = alo[:], ahi[:]
    for axis in range(3):
        if lo[axis] < blo[axis]:
            piece_hi = hi[:]
            piece_hi[axis] = blo[axis]
            out.append(Box((lo[0], lo[1], lo[2]), (piece_hi[0], piece_hi[1], piece_hi[2]), a.name))
        if bhi[axis] < hi[axis]:
            piece_lo = lo[:]
            piece_lo[axis] = bhi[axis]
            out.append(Box((piece_lo[0], piece_lo[1], piece_lo[2]), (hi[0], hi[1], hi[2]), a.name))
        lo[axis], hi[axis] = blo[axis], bhi[axis]
    return out


@lru_cache(maxsize=64)
def soil_boxes(site: Box, free_space: tuple[Box, ...]) -> tuple[Box, ...]:
    """Unexcavated soil: everything below z = 0 near the site, minus the free boxes."""
    slab = Box(
        (site.lo[0] - SOIL_APRON_M, site.lo[1] - SOIL_APRON_M, site.lo[2] - SOIL_APRON_M),
        (site.hi[0] + SOIL_APRON_M, site.hi[1] + SOIL_APRON_M, 0.0),
        "soil",
    )
    pieces = [slab]
    for free in free_space:
        pieces = [p for piece in pieces for p in subtract(piece, free)]
    return tuple(p for p in pieces if p.volume_m3 > 1e-12)


@dataclass(frozen=True)
class Violation:
    """The first broken rule on a path: which rule, between what, how close, at which sample."""

    kind: Literal["obstacle", "soil", "self"]
    pair: tuple[str, str]
    distance_m: float  # signed; negative = penetration
    required_m: float
    sample: int


@dataclass(frozen=True)
class ClearanceReport:
    """Closest approach to any buried box over the checked samples, and the first violation."""

    min_clearance_m: float
    closest_pair: tuple[str, str]
    violation: Violation | None

    @property
    def ok(self) -> bool:
        """True when no rule was broken."""
        return self.violation is None


def _half_extents(shape: coal.CollisionGeometry) -> np.ndarray:
    if isinstance(shape, coal.Box):
        return np.asarray(shape.halfSide, dtype=float)
    if isinstance(shape, coal.Cylinder):
        return np.array([shape.radius, shape.radius, shape.halfLength])
    raise TypeError(f"only box and cylinder collision geometry is supported, got {type(shape)}")


def _aabb_gap(glo: np.ndarray, ghi: np.ndarray, blo: np.ndarray, bhi: np.ndarray) -> np.ndarray:
    """Lower bound on the distance between AABBs: (G, 3) vs (B, 3) -> (G, B)."""
    gap = np.maximum(blo[None] - ghi[:, None], glo[:, None] - bhi[None])
    return np.linalg.norm(np.clip(gap, 0.0, None), axis=2)


class _Boxes:
    """Axis-aligned boxes as arrays plus their coal shapes, for vectorised culling."""

    def __init__(self, boxes: Sequence[Box]):
        self.boxes = tuple(boxes)
        self.lo = np.array([b.lo for b in boxes], dtype=float).reshape(-1, 3)
        self.hi = np.array([b.hi for b in boxes], dtype=float).reshape(-1, 3)
        self.tol = np.array([b.tolerance_m for b in boxes], dtype=float)
        self.shapes = [coal.Box(np.asarray(b.size, dtype=float)) for b in boxes]
        self.poses = [coal.Transform3s(np.eye(3), b.centre) for b in boxes]


class _Poses:
    """coal transforms of one sample's placements, built only for the geometries queried."""

    def __init__(self, placements: list[Any]):  # pin.SE3 (untyped)
        self._placements = placements
        self._cache: dict[int, coal.Transform3s] = {}

    def __getitem__(self, i: int) -> coal.Transform3s:
        pose = self._cache.get(i)
        if pose is None:
            p = self._placements[i]
            pose = self._cache[i] = coal.Transform3s(p.rotation, p.translation)
        return pose


class ClearanceChecker:
    """All clearance rules for one tool against one set of obstacles and free space."""

    def __init__(
        self,
        arm: RexArm,
        tool: str,
        obstacles: Sequence[Box],
        free_space: Sequence[Box],
        site: Box,
        soil_slack_m: float = SOIL_SLACK_M,
    ):
        self.arm = arm
        shank, cutter = TOOL_LINKS[arm.check_tool(tool)]
        self.links: tuple[str, ...] = ARM_LINKS + shank + cutter + TRUCK_LINKS
        self.gids = arm.geometry_ids(self.links)
        geoms = arm.collision_model.geometryObjects
        self.shapes = [geoms[g].geometry for g in self.gids]
        self.half_local = np.array([_half_extents(s) for s in self.shapes])
        n_moving = len(ARM_LINKS) + len(shank) + len(cutter)
        self.moving = np.arange(n_moving)
        self.in_soil_rule = np.array([name not in cutter for name in self.links[:n_moving]])
        self.obstacles = _Boxes(obstacles)
        self.soil = _Boxes(soil_boxes(site, tuple(free_space)))
        self.soil_slack_m = soil_slack_m
        idx = {name: i for i, name in enumerate(self.links)}
        tool_links = shank + cutter
        self.self_pairs = [
            (idx[t], idx[o]) for t in tool_links for o in SELF_TOOL_LINKS + TRUCK_LINKS
        ]
        self.self_pairs += [(idx[a], idx[t]) for a in SELF_TRUCK_LINKS for t in TRUCK_LINKS]
        self._self_i = np.array([i for i, _ in self.self_pairs])
        self._self_j = np.array([j for _, j in self.self_pairs])
        self._req = coal.DistanceRequest()
        self._res = coal.DistanceResult()

    def _poses(self, q: np.ndarray) -> tuple[_Poses, np.ndarray, np.ndarray]:
        self.arm.update_geometry(q)
        omg = self.arm.collision_data.oMg
        placements = [omg[g] for g in self.gids]
        rots = np.array([p.rotation for p in placements])
        centres = np.array([p.translation for p in placements])
        half = np.einsum("gij,gj->gi", np.abs(rots), self.half_local)
        return _Poses(placements), centres - half, centres + half

    def _distance(
        self,
        i: int,
        pose_i: coal.Transform3s,
        shape_j: coal.CollisionGeometry,
        pose_j: coal.Transform3s,
    ) -> float:
        self._res.clear()  # a reused DistanceResult silently keeps stale values otherwise
        return float(coal.distance(self.shapes[i], pose_i, shape_j, pose_j, self._req, self._res))

    def distances(self, q: np.ndarray) -> dict[tuple[str, str], float]:
        """Exact signed distance of every moving geometry to every buried box (for tests, views)."""
        poses, _, _ = self._poses(np.asarray(q, dtype=float))
        obs = self.obstacles
        return {
            (self.links[i], b.name): self._distance(i, poses[i], obs.shapes[j], obs.poses[j])
            for i in map(int, self.moving)
            for j, b in enumerate(obs.boxes)
        }

    def check(self, q: np.ndarray) -> ClearanceReport:
        """All rules at one configuration."""
        return self.check_path(np.asarray(q, dtype=float)[None])

    def check_path(self, qs: np.ndarray, stop_at_first: bool = True) -> ClearanceReport:
        """All rules at every row of qs; the violation (if any) is the first in row order."""
        best, best_pair = np.inf, ("", "")
        first: Violation | None = None
        obs, soil, mov = self.obstacles, self.soil, self.moving
        max_tol = float(obs.tol.max()) if obs.tol.size else 0.0
        for k, q in enumerate(qs):
            poses, glo, ghi = self._poses(q)
            found: Violation | None = None
            if obs.boxes:
                gap = _aabb_gap(glo[mov], ghi[mov], obs.lo, obs.hi)
                order = np.argsort(gap, axis=None)
                for flat in order:
                    i, j = divmod(int(flat), len(obs.boxes))
                    if gap[i, j] >= max(best, max_tol):
                        break
                    if gap[i, j] >= max(best, obs.tol[j]):
                        continue
                    d = self._distance(i, poses[i], obs.shapes[j], obs.poses[j])
                    pair = (self.links[i], obs.boxes[j].name)
                    if d < best:
                        best, best_pair = d, pair
                    if d < obs.tol[j] and found is None:
                        found = Violation("obstacle", pair, d, float(obs.tol[j]), k)
            if found is None and soil.boxes:
                sm = mov[self.in_soil_rule]
                gap = _aabb_gap(glo[sm], ghi[sm], soil.lo, soil.hi)
                for a, j in zip(*np.nonzero(gap <= 0.0), strict=True):
                    i = int(sm[a])
                    d = self._distance(i, poses[i], soil.shapes[j], soil.poses[j])
                    if d < -self.soil_slack_m:
                        found = Violation("soil", (self.links[i], "soil"), d, -self.soil_slack_m, k)
                        break
            if found is None:
                touching = np.all(
                    (glo[self._self_i] <= ghi[self._self_j])
                    & (glo[self._self_j] <= ghi[self._self_i]),
                    axis=1,
                )
                for p in np.nonzero(touching)[0]:
                    i, j = self.self_pairs[p]
                    d = self._distance(i, poses[i], self.shapes[j], poses[j])
                    if d < 0.0:
                        found = Violation("self", (self.links[i], self.links[j]), d, 0.0, k)
                        break
            if found is not None and first is None:
                first = found
                if stop_at_first:
                    break
        return ClearanceReport(float(best), best_pair, first)
