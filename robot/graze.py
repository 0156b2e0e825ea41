"""Where an arm link grazed the soil: the failure's geometry, for a planner that widens the hole.

A motion that breaks the soil rule names the link that met the soil. Planned again with the links
free to pass through soil, the motion shows where they would go: this module sweeps the links
along that path and keeps the points of their volumes that lie in unexcavated soil (below the
ground, outside every free box), grouped by the side of the opening they lie on. Each group's
bounding box is soil that would have to go for the arm to pass. Points are a lattice over a
link's local bounding box, so a cylinder's corners count too (conservative by the lattice step).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from itertools import pairwise

import numpy as np

from robot.clearance import Box
from robot.leg_sampling import leg_samples
from robot.model import RexArm

LATTICE_STEP_M = 0.03  # spacing of the points sampled in a link's volume [m]
LEG_STEP_M = 0.03  # largest move of any arm point between the leg's samples [m]


@dataclass(frozen=True)
class Graze:
    """The soil a link met on a leg: its bounding box (site frame [m]) and where it lies."""

    link: str  # the link that went deepest (others may share the box)
    soil: Box  # the bounding box of the links' points in unexcavated soil
    outside_site: bool  # some of those points lie beyond the site's footprint (not to be dug)
    depth_m: float  # how far the deepest of them lies below the ground [m]
    side: str = "over"  # which side of the opening: -x, +x, -y, +y, or over it


def _lattice(arm: RexArm, link: str) -> tuple[int, np.ndarray]:
    """The link's geometry index and points over its local bounding box, (P, 3) [m]."""
    gid = arm.collision_model.getGeometryId(f"{link}_0")
    geometry = arm.collision_model.geometryObjects[gid].geometry
    geometry.computeLocalAABB()
    lo, hi = np.asarray(geometry.aabb_local.min_), np.asarray(geometry.aabb_local.max_)
    axes = [np.linspace(lo[k], hi[k], max(2, int(np.ceil((hi[k] - lo[k]) / LATTICE_STEP_M)) + 1))
            for k in range(3)]
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
    return gid, grid


def _in_soil(points: np.ndarray, free_lo: np.ndarray, free_hi: np.ndarray,
             top_z_m: float) -> np.ndarray:
    """Which points lie below the ground and outside every free box ((B, 3) corners)."""
    below = points[:, 2] < top_z_m
    if not below.any() or not len(free_lo):
        return np.asarray(below)
    under = points[below]
    # only the boxes that overlap the points' bounding box can hold one of them: the same
    # answer, without testing every point against every box of the site
    near = np.all((free_lo <= under.max(axis=0)) & (free_hi >= under.min(axis=0)), axis=1)
    soil = np.zeros(len(points), dtype=bool)
    if not near.any():
        soil[below] = True
        return soil
    p = under[:, None, :]
    free = np.any(np.all((p >= free_lo[near][None]) & (p <= free_hi[near][None]), axis=2), axis=1)
    soil[np.flatnonzero(below)[~free]] = True
    return soil


GRAZING_LINKS = ("stick", "telescope", "wrist_pitch_link", "wrist_yaw_link", "flange")
SIDES = ("-x", "+x", "-y", "+y", "over")  # where soil lies from the opening (over: above it)


# the column order in which a tie of gaps is won: as max() over (gap, name) pairs breaks it,
# by the larger name ("-y" > "-x" > "+y" > "+x")
_TIE_ORDER = ("-y", "-x", "+y", "+x")


def _sides(points: np.ndarray, around: Box) -> np.ndarray:
    """Which side of `around`'s footprint each point lies on (the farthest out), (P,) names."""
    lo, hi = np.asarray(around.lo, dtype=float), np.asarray(around.hi, dtype=float)
    gaps = np.stack([lo[1] - points[:, 1], lo[0] - points[:, 0],
                     points[:, 1] - hi[1], points[:, 0] - hi[0]], axis=1)  # in _TIE_ORDER
    pick = np.argmax(gaps, axis=1)  # the first of equal gaps: the tie's winner
    names = np.array(_TIE_ORDER)[pick]
    return np.where(gaps[np.arange(len(points)), pick] > 0.0, names, "over")


def _placements(arm: RexArm, gids: Sequence[int], qs: np.ndarray) -> np.ndarray:
    """Each geometry's placement in the site frame at each configuration, (G, N, 4, 4)."""
    out = np.empty((len(gids), len(qs), 4, 4))
    for i, q in enumerate(qs):  # one kinematics pass serves every link
        arm.update_geometry(np.asarray(q, dtype=float))
        for j, gid in enumerate(gids):
            out[j, i] = arm.collision_data.oMg[gid].homogeneous
    return out


def _soil_points(local: np.ndarray, placements: np.ndarray, free_lo: np.ndarray,
                 free_hi: np.ndarray, top_z_m: float) -> np.ndarray:
    """The points of a link's lattice `local` in unexcavated soil at any placement, (P, 3)."""
    homogeneous = np.hstack([local, np.ones((len(local), 1))])
    reach = float(np.linalg.norm(local, axis=1).max())  # the lattice's radius about its frame
    hits: list[np.ndarray] = [np.empty((0, 3))]
    # a placement whose frame lies this far above the ground has the whole link above it
    for placement in placements[placements[:, 2, 3] - reach < top_z_m]:
        points = (homogeneous @ placement.T)[:, :3]
        inside = _in_soil(points, free_lo, free_hi, top_z_m)
        if inside.any():
            hits.append(points[inside])
    return np.concatenate(hits)


def swept_grazes(
    arm: RexArm,
    tool: str,
    waypoints: Sequence[np.ndarray],
    free_space: Sequence[Box],
    site: Box,
    around: Box,
    links: Sequence[str] = GRAZING_LINKS,
) -> tuple[Graze, ...]:
    """The soil the arm's links pass through on the joint path `waypoints`, one box per side.

    Args:
        arm: the arm model.
        tool: the mounted tool (it sets how the legs are sampled).
        waypoints: the path's joint configurations, joined by straight legs.
        free_space: the excavated boxes the motion was planned with [m].
        site: the site box; its top is the ground [m].
        around: the opening the tool works in: the soil is grouped by its side of it [m].
        links: the links whose volumes count (the cutting tool's own does not).

    Returns:
        One `Graze` per side of the opening where links met soil, deepest first.
    """
    qs = [np.asarray(waypoints[0], dtype=float)[None]]
    for a, b in pairwise(waypoints):
        qs.append(leg_samples(arm, tool, np.asarray(a), np.asarray(b), LEG_STEP_M)[1:])
    path = np.concatenate(qs)
    lattices = [_lattice(arm, link) for link in links]
    placements = _placements(arm, [gid for gid, _ in lattices], path)
    free_lo = np.array([b.lo for b in free_space], dtype=float).reshape(-1, 3)
    free_hi = np.array([b.hi for b in free_space], dtype=float).reshape(-1, 3)
    by_side: dict[str, list[tuple[str, np.ndarray]]] = {}
    for link, (_, local), placed in zip(links, lattices, placements, strict=True):
        points = _soil_points(local, placed, free_lo, free_hi, float(site.hi[2]))
        if not len(points):
            continue
        sides = _sides(points, around)
        for side in SIDES:
            mine = points[sides == side]
            if len(mine):
                by_side.setdefault(side, []).append((link, mine))
    found = []
    for side, parts in by_side.items():
        deepest = min(parts, key=lambda part: float(part[1][:, 2].min()))[0]
        found.append(_graze(deepest, np.concatenate([p for _, p in parts]), site, side))
    return tuple(sorted(found, key=lambda g: -g.depth_m))


def _graze(link: str, points: np.ndarray, site: Box, side: str) -> Graze:
    lo, hi = points.min(axis=0), points.max(axis=0)
    beyond = bool(np.any(lo[:2] < np.asarray(site.lo[:2]) - 1e-9)
                  or np.any(hi[:2] > np.asarray(site.hi[:2]) + 1e-9))
    box = Box((float(lo[0]), float(lo[1]), float(lo[2])),
              (float(hi[0]), float(hi[1]), float(hi[2])), f"{link} graze")
    return Graze(link, box, beyond, float(site.hi[2] - lo[2]), side)
