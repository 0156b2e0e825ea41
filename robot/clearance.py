"""Clearance: coal signed distances from the arm and mounted tool to buried boxes, soil and itself.

Three rules, checked per configuration: every moving geometry keeps each buried box's tolerance;
the arm and the tool's shank stay in free space (above z = 0 or inside a caller's free box), only
the cutting zone may enter soil; the tool touches neither the truck nor the boom, stick and
telescope. Soil is represented as boxes: a slab around the site minus the free boxes. An AABB
bound culls pairs before the exact coal query, so a path of many samples stays cheap.
"""

from __future__ import annotations

from bisect import bisect_right
from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache
from itertools import accumulate
from typing import Any, Literal

import coal
import numpy as np

from robot.boxes import SOIL_APRON_M, Box, soil_boxes, subtract
from robot.clearance_cache import CoalQuery, obstacle_arrays, soil_arrays
from robot.culling import Candidates, aabb_sq_gaps, aabb_touch, by_sample, half_extents
from robot.model import ARM_LINKS, TOOL_LINKS, TRUCK_LINKS, RexArm

__all__ = ["SOIL_APRON_M", "Box", "ClearanceChecker", "ClearanceReport", "Violation",
           "soil_boxes", "subtract"]  # Box and the soil live in robot.boxes; re-exported
SOIL_SLACK_M = 0.01  # an arm link may graze soil this deep (the wall of a hole it works in)
# A tool's shank follows its cutting zone into the cut (an auger's shaft, an air-knife lance), so
# it may meet the soil the zone is loosening a little deeper; it carries no load from the soil.
SHANK_SOIL_SLACK_M = 0.025
SELF_TOOL_LINKS = ("turret", "boom", "stick", "telescope")
SELF_TRUCK_LINKS = ("stick", "telescope", "wrist_pitch_link", "wrist_yaw_link", "flange")


@dataclass(frozen=True)
class Violation:
    """The first broken rule on a path: which rule, between what, how close, at which sample."""

    kind: Literal["obstacle", "soil", "self"]
    pair: tuple[str, str]
    distance_m: float  # signed; negative = penetration
    required_m: float
    sample: int


Approach = tuple[float, tuple[str, str]]  # closest distance to a buried box [m] and its pair


@dataclass(frozen=True)
class ClearanceReport:
    """Closest approach to any buried box over the checked samples, and the first violation.

    `at_marks[t]` is the closest approach over the samples before `marks[t]`, when the check
    was given marks (a path of several legs checked at once, each leg's own answer kept).
    """

    min_clearance_m: float
    closest_pair: tuple[str, str]
    violation: Violation | None
    at_marks: tuple[Approach, ...] = ()

    @property
    def ok(self) -> bool:
        """True when no rule was broken."""
        return self.violation is None


class _ToolGeometries(dict[str, "ToolGeometry"]):
    """Each tool's geometry arrays, by tool."""


Pose = Any  # a pinocchio SE3 (untyped), or a coal Transform3s


class _Poses:
    """One sample's pinocchio placements by geometry index (each read when queried).

    coal takes a pinocchio SE3 where it wants a Transform3s (pinocchio registers the implicit
    conversion, a copy of rotation and translation), so no transform is built in Python.
    """

    def __init__(self, omg: Any, gids: Sequence[int]):  # pinocchio's oMg (untyped)
        self._omg = omg
        self._gids = gids

    def __getitem__(self, i: int) -> Pose:
        return self._omg[self._gids[i]]


@dataclass(frozen=True, eq=False)
class ToolGeometry:
    """What a checker needs of the arm with one tool mounted; fixed per arm and tool."""

    links: tuple[str, ...]
    gids: list[int]
    shapes: list[coal.CollisionGeometry]
    half4: np.ndarray  # (G, 4, 1) half extents in each geometry's frame, homogeneous (a 0 below)
    parent: np.ndarray  # (G,) parent joint
    place: np.ndarray  # (G, 4, 4) placement in the parent joint
    moving: np.ndarray
    in_soil_rule: np.ndarray
    soil_moving: np.ndarray
    self_pairs: list[tuple[int, int]]
    self_i: np.ndarray
    self_j: np.ndarray


def _tool_geometry(arm: RexArm, tool: str) -> ToolGeometry:
    """The tool's geometry arrays, made once per arm and tool (kept on the arm's context)."""
    per_tool = arm.context.made(_ToolGeometries, _ToolGeometries)
    cached = per_tool.get(tool)
    if cached is not None:
        return cached
    shank, cutter = TOOL_LINKS[arm.check_tool(tool)]
    links: tuple[str, ...] = ARM_LINKS + shank + cutter + TRUCK_LINKS
    gids = arm.geometry_ids(links)
    geoms = arm.collision_model.geometryObjects
    shapes = [geoms[g].geometry for g in gids]
    n_moving = len(ARM_LINKS) + len(shank) + len(cutter)
    moving = np.arange(n_moving)
    in_soil_rule = np.array([name not in cutter for name in links[:n_moving]])
    idx = {name: i for i, name in enumerate(links)}
    self_pairs = [(idx[t], idx[o]) for t in shank + cutter for o in SELF_TOOL_LINKS + TRUCK_LINKS]
    self_pairs += [(idx[a], idx[t]) for a in SELF_TRUCK_LINKS for t in TRUCK_LINKS]
    half_local = np.array([half_extents(s) for s in shapes])
    geometry = per_tool[tool] = ToolGeometry(
        links, gids, shapes,
        np.concatenate([half_local, np.zeros((len(gids), 1))], axis=1)[:, :, None],
        np.array([geoms[g].parentJoint for g in gids]),
        np.array([geoms[g].placement.homogeneous for g in gids]),
        moving, in_soil_rule, moving[in_soil_rule], self_pairs,
        np.array([i for i, _ in self_pairs]), np.array([j for _, j in self_pairs]),
    )
    return geometry


_NO_GAPS = np.zeros((0, 0))  # no buried boxes: no obstacle gaps
AABB_MARGIN_M = 1e-9  # culling AABBs grow by this, so numpy FK rounding never culls a real pair


@lru_cache(maxsize=64)
def _slacks(links: tuple[str, ...], shank: tuple[str, ...], soil_slack_m: float,
            ) -> tuple[float, ...]:
    """How deep each link may graze soil [m]: the tool's shank deeper than the rest."""
    return tuple(max(soil_slack_m, SHANK_SOIL_SLACK_M) if link in shank else soil_slack_m
                 for link in links)


class ClearanceChecker:
    """All clearance rules for one tool against one set of obstacles and free space.

    A path is culled in numpy for all samples at once (batched FK, AABBs a hair larger than
    exact so culling is conservative); only samples with a pair the AABBs cannot clear get
    pinocchio placements and exact coal distances, in the same order as a per-sample check.
    """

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
        g = _tool_geometry(arm, tool)
        self.links, self.gids, self.shapes = g.links, g.gids, g.shapes
        self._half4, self._parent, self._place = g.half4, g.parent, g.place
        self.moving, self.in_soil_rule, self._soil_moving = g.moving, g.in_soil_rule, g.soil_moving
        self.self_pairs, self._self_i, self._self_j = g.self_pairs, g.self_i, g.self_j
        self.obstacles = obstacle_arrays(arm, tuple(obstacles))
        self._tol: list[float] = self.obstacles.tol.tolist()  # per box [m]
        self._max_tol = max(self._tol, default=0.0)
        self.soil = soil_arrays(arm, site, tuple(free_space))
        self.soil_slack_m = soil_slack_m
        self._slack = _slacks(self.links, TOOL_LINKS[tool][0], soil_slack_m)
        # one request and result per arm (the result is cleared before every query)
        self._req, self._res = arm.context.made(CoalQuery, CoalQuery).pair

    def _exact_poses(self, q: np.ndarray) -> _Poses:
        """Pinocchio placements at q (the exact distances use these, never the numpy FK)."""
        self.arm.update_geometry(q)
        return _Poses(self.arm.collision_data.oMg, self.gids)

    def _aabbs(self, qs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """World AABBs of every geometry at every sample: (G, N, 3) lo and hi, slightly grown."""
        joints = self.arm.joint_transforms_batch(qs)[self._parent]
        g, n = joints.shape[:2]
        # one (4N x 4) @ (4 x 4) product per geometry, not N small ones
        place = (joints.reshape(g, 4 * n, 4) @ self._place).reshape(g, n, 4, 4)
        half = (np.abs(place).reshape(g, 4 * n, 4) @ self._half4).reshape(g, n, 4)
        half += AABB_MARGIN_M  # on the whole (contiguous) block; the 4th column is dropped
        half = half[..., :3]
        centres = place[..., :3, 3]
        return centres - half, centres + half

    def _distance(
        self,
        i: int,
        pose_i: Pose,
        shape_j: coal.CollisionGeometry,
        pose_j: Pose,
    ) -> float:
        self._res.clear()  # a reused DistanceResult silently keeps stale values otherwise
        return float(coal.distance(self.shapes[i], pose_i, shape_j, pose_j, self._req, self._res))

    def distances(self, q: np.ndarray) -> dict[tuple[str, str], float]:
        """Exact signed distance of every moving geometry to every buried box (for tests, views).

        Args:
            q: the arm's configuration [rad, m].

        Returns:
            Per (link, box name), the signed distance [m] (negative: penetration).
        """
        poses = self._exact_poses(np.asarray(q, dtype=float))
        obs = self.obstacles
        return {
            (self.links[i], b.name): self._distance(i, poses[i], *obs.coal(j))
            for i in map(int, self.moving)
            for j, b in enumerate(obs.boxes)
        }

    def check(self, q: np.ndarray) -> ClearanceReport:
        """All rules at one configuration.

        Args:
            q: the arm's configuration [rad, m].

        Returns:
            The report of `check_path` over that one row.
        """
        return self.check_path(np.asarray(q, dtype=float)[None])

    def check_in_turn(self, legs: Sequence[np.ndarray]) -> tuple[int, ClearanceReport]:
        """Legs (each its samples) checked as one path: how many keep every rule, in turn.

        The count stops before the first leg that breaks a rule; `at_marks[t]` of the report is
        the closest approach over legs 0..t, each leg's answer being the one it gets alone.

        Args:
            legs: each leg's configurations (M_t, nq) [rad, m], in order.

        Returns:
            How many legs, from the first, keep every rule, and the report of the whole path.
        """
        marks = list(accumulate(len(leg) for leg in legs))  # = np.cumsum(...).tolist()
        rep = self.check_path(np.concatenate(legs), marks=marks)
        kept = len(legs) if rep.violation is None else bisect_right(marks, rep.violation.sample)
        return kept, rep

    def check_path(
        self, qs: np.ndarray, stop_at_first: bool = True, marks: Sequence[int] = ()
    ) -> ClearanceReport:
        """All rules at every row of qs; the violation (if any) is the first in row order.

        With `marks` (ascending row indices), the report also keeps the closest approach over
        the rows before each mark. Checking legs together gives each leg's answer as checking
        it alone would: a violation never depends on the closest approach so far (a pair is
        measured whenever its bound is under its tolerance), and a pair skipped because its
        bound exceeds the closest approach so far cannot be closer.

        Args:
            qs: configurations, one per row (N, nq) [rad, m]; a single q is one row.
            stop_at_first: stop at the first sample that breaks a rule (its violation is the
                report's either way; without stopping, the closest approach covers every row).
            marks: ascending row indices at which to keep the closest approach so far.

        Returns:
            The closest approach to a buried box and its pair, the first violation (or None)
            and, per mark, the closest approach over the rows before it.
        """
        qs = np.asarray(qs, dtype=float).reshape(-1, self.arm.model.nq)
        best, best_pair = np.inf, ("", "")
        first: Violation | None = None
        n = len(qs)
        cand = self._candidates(qs) if n else None
        if cand is None:  # no rows, or nothing can be near: no exact work
            return ClearanceReport(float(best), best_pair, None,
                                   tuple((float(best), best_pair) for _ in marks))
        at_marks: list[Approach] = []
        next_mark = marks[0] if marks else n + 1
        max_tol = self._max_tol
        soil_at, self_at, gmin_o = cand.soil, cand.self_, cand.gmin
        # Without obstacles only the samples whose soil or self pairs can touch need exact work.
        rows = range(n) if self.obstacles.boxes else [
            k for k in range(n) if soil_at[k] or self_at[k]]
        for k in rows:
            while next_mark <= k:
                at_marks.append((float(best), best_pair))
                next_mark = marks[len(at_marks)] if len(at_marks) < len(marks) else n + 1
            near_obstacle = gmin_o[k] < max(best, max_tol)
            if not (near_obstacle or soil_at[k] or self_at[k]):
                continue
            best, best_pair, found = self._exact(qs[k], k, cand, near_obstacle, best, best_pair)
            if found is not None and first is None:
                first = found
                if stop_at_first:
                    break
        at_marks += [(float(best), best_pair)] * (len(marks) - len(at_marks))
        return ClearanceReport(float(best), best_pair, first, tuple(at_marks))

    def _candidates(self, qs: np.ndarray) -> Candidates | None:
        """Cull every pair at every sample by AABBs; None when no pair can need exact work."""
        obs, sm, n = self.obstacles, self._soil_moving, len(qs)
        glo, ghi = self._aabbs(qs)  # (G, N, 3)
        # Obstacles: the smallest AABB gap of each sample decides whether it needs exact work;
        # its pairs are measured in the order of their gaps. The gaps stay squared: only the
        # rows of the samples measured are rooted and sorted (`Candidates.gaps_at`).
        gmin_o: list[float] = [np.inf] * n
        sq = _NO_GAPS
        if obs.boxes:
            nm = len(self.moving)  # the moving geometries lead the links
            sq = aabb_sq_gaps(glo[:nm], ghi[:nm], obs.lo, obs.hi)
            gmin_o = np.sqrt(sq.min(axis=1)).tolist()
        # Soil and self: a pair can touch at a sample only if its boxes over the path touch.
        # (Each geometry's box over the path: reduced along a contiguous axis, as numpy reduces
        # the middle axis of (G, N, 3) several times slower; min and max are exact either way.)
        plo = np.ascontiguousarray(glo.transpose(0, 2, 1)).min(axis=2)  # (G, 3)
        phi = np.ascontiguousarray(ghi.transpose(0, 2, 1)).max(axis=2)
        soil = self.soil
        soil_a, soil_b = np.nonzero(aabb_touch(plo[sm], phi[sm], soil.lo, soil.hi))
        soil_at: list[Sequence[tuple[int, int]]] = [()] * n
        if soil_a.size:
            soil_a = sm[soil_a]
            touch = np.asarray(((soil.lo[soil_b, None] <= ghi[soil_a])
                                & (glo[soil_a] <= soil.hi[soil_b, None])).all(axis=2))
            soil_at = by_sample(touch, list(zip(soil_a.tolist(), soil_b.tolist(), strict=True)), n)
        si, sj = self._self_i, self._self_j
        self_p = np.nonzero(((plo[si] <= phi[sj]) & (plo[sj] <= phi[si])).all(axis=1))[0]
        self_at: list[Sequence[tuple[int, int]]] = [()] * n
        if self_p.size:
            si, sj = si[self_p], sj[self_p]
            touch = np.asarray(((glo[si] <= ghi[sj]) & (glo[sj] <= ghi[si])).all(axis=2))
            self_at = by_sample(touch, [self.self_pairs[p] for p in self_p.tolist()], n)
        if not (obs.boxes or soil_a.size or self_p.size):
            return None
        return Candidates(gmin_o, sq, soil_at, self_at)

    def _exact(
        self, q: np.ndarray, k: int, cand: Candidates, near_obstacle: bool,
        best: float, best_pair: tuple[str, str],
    ) -> tuple[float, tuple[str, str], Violation | None]:
        """Exact distances at sample k (configuration q) for the pairs culling left.

        Obstacle pairs in the order of their gaps while a gap is under the closest approach so
        far or the box's tolerance; then soil pairs, then self pairs, up to a broken rule.
        Returns the closest approach so far, its pair and the sample's violation (or None).
        """
        poses = self._exact_poses(q)
        found: Violation | None = None
        if near_obstacle:
            obs, tol, n_boxes, max_tol = self.obstacles, self._tol, len(self._tol), self._max_tol
            gap, order = cand.gaps_at(k)
            for flat in order:
                if gap[flat] >= max(best, max_tol):
                    break
                i, j = divmod(flat, n_boxes)
                if gap[flat] >= max(best, tol[j]):
                    continue
                d = self._distance(i, poses[i], *obs.coal(j))
                pair = (self.links[i], obs.boxes[j].name)
                if d < best:
                    best, best_pair = d, pair
                if d < tol[j] and found is None:
                    found = Violation("obstacle", pair, d, tol[j], k)
        if found is None:
            soil = self.soil
            for i, b in cand.soil[k]:  # by geometry, then box, as ever
                d = self._distance(i, poses[i], *soil.coal(b))
                if d < -self._slack[i]:
                    found = Violation("soil", (self.links[i], "soil"), d, -self._slack[i], k)
                    break
        if found is None:
            for i, j in cand.self_[k]:
                d = self._distance(i, poses[i], self.shapes[j], poses[j])
                if d < 0.0:
                    found = Violation("self", (self.links[i], self.links[j]), d, 0.0, k)
                    break
        return best, best_pair, found
