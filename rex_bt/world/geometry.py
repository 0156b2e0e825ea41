"""Axis-aligned cuboids in the paper's face representation, in the site frame [m].

The site frame is z-up with its origin at a surface corner of the site; soil occupies z <= 0.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable
from dataclasses import dataclass

from rex_bt.errors import GeometryError

Vec3 = tuple[float, float, float]
AXES = ("x", "y", "z")
EPS_M = 1e-9


@dataclass(frozen=True, slots=True)
class Cuboid:
    """Face representation: the min and max face of each axis [m], in the site frame."""

    lo: Vec3
    hi: Vec3

    def __post_init__(self) -> None:
        lo, hi = self.lo, self.hi
        # the common case in three comparisons (a run makes tens of thousands of cuboids); the
        # loop below gives the same verdict, and says which face is wrong
        if type(lo) is tuple and type(hi) is tuple and len(lo) == 3 and len(hi) == 3 and (
                hi[0] >= lo[0] - EPS_M and hi[1] >= lo[1] - EPS_M and hi[2] >= lo[2] - EPS_M):
            return
        for axis, a, b in zip(AXES, lo, hi, strict=True):
            if b < a - EPS_M:
                raise GeometryError(f"cuboid max_{axis}={b} is below min_{axis}={a}")

    @staticmethod
    def from_bounds(
        min_x: float, max_x: float, min_y: float, max_y: float, min_z: float, max_z: float
    ) -> Cuboid:
        """Build from the six face values, the paper's order."""
        return Cuboid((min_x, min_y, min_z), (max_x, max_y, max_z))

    @property
    def size(self) -> Vec3:
        """Edge lengths [m]."""
        return (self.hi[0] - self.lo[0], self.hi[1] - self.lo[1], self.hi[2] - self.lo[2])

    @property
    def center(self) -> Vec3:
        """Centre point [m]."""
        return (
            0.5 * (self.lo[0] + self.hi[0]),
            0.5 * (self.lo[1] + self.hi[1]),
            0.5 * (self.lo[2] + self.hi[2]),
        )

    @property
    def volume(self) -> float:
        """Volume [m^3]."""
        sx, sy, sz = self.size
        return max(sx, 0.0) * max(sy, 0.0) * max(sz, 0.0)

    def is_degenerate(self, eps_m: float = 1e-6) -> bool:
        """Tell whether any edge is shorter than `eps_m` (zero volume, SELP step 5)."""
        return min(self.size) <= eps_m

    def intersection(self, other: Cuboid) -> Cuboid | None:
        """Return the common volume, or None when they share no positive volume."""
        lo = (
            max(self.lo[0], other.lo[0]), max(self.lo[1], other.lo[1]), max(self.lo[2], other.lo[2])
        )
        hi = (
            min(self.hi[0], other.hi[0]), min(self.hi[1], other.hi[1]), min(self.hi[2], other.hi[2])
        )
        if hi[0] - lo[0] <= EPS_M or hi[1] - lo[1] <= EPS_M or hi[2] - lo[2] <= EPS_M:
            return None
        return Cuboid(lo, hi)

    def overlaps(self, other: Cuboid) -> bool:
        """Tell whether the two share positive volume (touching faces do not overlap)."""
        return self.intersection(other) is not None

    def contains(self, other: Cuboid, eps_m: float = EPS_M) -> bool:
        """Tell whether `other` lies wholly inside this cuboid."""
        return all(
            a - eps_m <= c and d <= b + eps_m
            for a, b, c, d in zip(self.lo, self.hi, other.lo, other.hi, strict=True)
        )

    def contains_point(self, p: Iterable[float], eps_m: float = EPS_M) -> bool:
        """Tell whether point `p` [m] is inside or on the boundary."""
        return all(
            a - eps_m <= v <= b + eps_m for a, b, v in zip(self.lo, self.hi, tuple(p), strict=True)
        )

    def translated(self, offset_m: Iterable[float]) -> Cuboid:
        """The same box moved by `offset_m` (x, y, z) [m]."""
        d = tuple(offset_m)
        return Cuboid((self.lo[0] + d[0], self.lo[1] + d[1], self.lo[2] + d[2]),
                      (self.hi[0] + d[0], self.hi[1] + d[1], self.hi[2] + d[2]))

    def inflated(self, margin_m: float) -> Cuboid:
        """Grown by `margin_m` on every face (negative shrinks, never past the centre)."""
        c = self.center
        lo = tuple(min(a - margin_m, m) for a, m in zip(self.lo, c, strict=True))
        hi = tuple(max(b + margin_m, m) for b, m in zip(self.hi, c, strict=True))
        return Cuboid(lo, hi)  # type: ignore[arg-type]

    def clipped(self, bounds: Cuboid) -> Cuboid | None:
        """Return the part inside `bounds`, or None when nothing is left."""
        return self.intersection(bounds)

    def distance_to(self, other: Cuboid) -> float:
        """Euclidean gap between the two boxes [m]; 0 when they touch or overlap."""
        gaps = [
            max(other.lo[i] - self.hi[i], self.lo[i] - other.hi[i], 0.0) for i in range(3)
        ]
        return float(sum(g * g for g in gaps) ** 0.5)

    def with_face(self, axis: int, side: int, value: float) -> Cuboid:
        """Return a copy with one face moved: `side` 0 sets min, 1 sets max of `axis` (0..2)."""
        lo, hi = list(self.lo), list(self.hi)
        (lo if side == 0 else hi)[axis] = value
        return Cuboid((lo[0], lo[1], lo[2]), (hi[0], hi[1], hi[2]))

    def as_dict(self) -> dict[str, float]:
        """Face values keyed like the paper's working memory (`min_x` ... `max_z`), in metres."""
        lo, hi = self.lo, self.hi  # the keys' order is the paper's: min_x, max_x, min_y, ...
        return {"min_x": round(float(lo[0]), 6), "max_x": round(float(hi[0]), 6),
                "min_y": round(float(lo[1]), 6), "max_y": round(float(hi[1]), 6),
                "min_z": round(float(lo[2]), 6), "max_z": round(float(hi[2]), 6)}


# --- Two-point representation (what world files and the paper's graphic simulator use) -------


@dataclass(frozen=True, slots=True)
class TwoPoint:
    """An axis-parallel object as two points on its axis plus a cross-section, site frame [m].

    `section_m` is (width, height): for an axis along x or y, width is the horizontal extent across
    the axis and height the vertical one; for a vertical axis, (x extent, y extent).
    """

    start: Vec3
    end: Vec3
    section_m: tuple[float, float]

    def __post_init__(self) -> None:
        differing = [i for i in range(3) if abs(self.start[i] - self.end[i]) > EPS_M]
        if len(differing) != 1:
            raise GeometryError(
                "two-point axis must run along exactly one site axis, "
                f"got {self.start} -> {self.end}"
            )
        if min(self.section_m) <= 0.0:
            raise GeometryError(f"two-point section must be positive, got {self.section_m}")

    @property
    def axis(self) -> int:
        """Index (0 x, 1 y, 2 z) of the site axis the object runs along."""
        return next(i for i in range(3) if abs(self.start[i] - self.end[i]) > EPS_M)

    @property
    def length_m(self) -> float:
        """Axis length [m]."""
        return abs(self.end[self.axis] - self.start[self.axis])


def _cross_axes(axis: int) -> tuple[int, int]:
    """Return the (width, height) axes across `axis`; height is z unless `axis` is z."""
    return {0: (1, 2), 1: (0, 2), 2: (0, 1)}[axis]


def two_point_to_cuboid(tp: TwoPoint) -> Cuboid:
    """Convert two-point to face representation (the paper's communications subgoal)."""
    axis = tp.axis
    lo = [0.0, 0.0, 0.0]
    hi = [0.0, 0.0, 0.0]
    lo[axis] = min(tp.start[axis], tp.end[axis])
    hi[axis] = max(tp.start[axis], tp.end[axis])
    for across, size in zip(_cross_axes(axis), tp.section_m, strict=True):
        lo[across] = tp.start[across] - 0.5 * size
        hi[across] = tp.start[across] + 0.5 * size
    return Cuboid((lo[0], lo[1], lo[2]), (hi[0], hi[1], hi[2]))


def principal_axis(c: Cuboid) -> int:
    """Return the horizontal axis (0 x, 1 y) an object runs along: its longer edge, x on ties."""
    sx, sy, _ = c.size
    return 1 if sy > sx + EPS_M else 0


def cuboid_to_two_point(c: Cuboid, axis: int | None = None) -> TwoPoint:
    """Two-point representation of `c` along `axis` (default: `principal_axis(c)`)."""
    axis = principal_axis(c) if axis is None else axis
    if c.size[axis] <= EPS_M:
        raise GeometryError(f"cuboid has no length along {AXES[axis]}: {c}")
    ctr = c.center
    start = list(ctr)
    end = list(ctr)
    start[axis] = c.lo[axis]
    end[axis] = c.hi[axis]
    wa, ha = _cross_axes(axis)
    return TwoPoint(
        (start[0], start[1], start[2]), (end[0], end[1], end[2]), (c.size[wa], c.size[ha])
    )


# --- Pure functions over cuboids ------------------------------------------------------------


def intersection(a: Cuboid, b: Cuboid) -> Cuboid | None:
    """Return the common volume of `a` and `b`, or None."""
    return a.intersection(b)


def clip(c: Cuboid, bounds: Cuboid) -> Cuboid | None:
    """Return the part of `c` inside `bounds` (e.g. the site), or None when none is left."""
    return c.clipped(bounds)


def clip_all(cuboids: Iterable[Cuboid], bounds: Cuboid) -> list[Cuboid]:
    """Every cuboid clipped to `bounds`, dropping those wholly outside."""
    return [k for k in (clip(c, bounds) for c in cuboids) if k is not None]


def inflate(c: Cuboid, tolerance_m: float) -> Cuboid:
    """`c` grown by `tolerance_m` on all six faces (a keep-out volume)."""
    return c.inflated(tolerance_m)


def _area_union_2d(rects: list[tuple[float, float, float, float]]) -> float:
    """Exact union area of (y0, y1, z0, z1) rectangles by coordinate compression."""
    if not rects:
        return 0.0
    ys = sorted({r[0] for r in rects} | {r[1] for r in rects})
    zs = sorted({r[2] for r in rects} | {r[3] for r in rects})
    yi = {v: i for i, v in enumerate(ys)}
    zi = {v: i for i, v in enumerate(zs)}
    covered = [[False] * (len(zs) - 1) for _ in range(len(ys) - 1)]
    for y0, y1, z0, z1 in rects:
        for i in range(yi[y0], yi[y1]):
            row = covered[i]
            for j in range(zi[z0], zi[z1]):
                row[j] = True
    area = 0.0
    for i, row in enumerate(covered):
        dy = ys[i + 1] - ys[i]
        area += dy * sum(zs[j + 1] - zs[j] for j, cov in enumerate(row) if cov)
    return area


def union_volume(cuboids: Iterable[Cuboid]) -> float:
    """Return the exact union volume [m^3]: a sweep in x over slabs of compressed y-z area."""
    boxes = [c for c in cuboids if c.volume > 0.0]
    xs = sorted({c.lo[0] for c in boxes} | {c.hi[0] for c in boxes})
    total = 0.0
    for x0, x1 in itertools.pairwise(xs):
        mid = 0.5 * (x0 + x1)
        rects = [(c.lo[1], c.hi[1], c.lo[2], c.hi[2]) for c in boxes if c.lo[0] <= mid < c.hi[0]]
        total += (x1 - x0) * _area_union_2d(rects)
    return total


def ends_on_site_faces(c: Cuboid, site: Cuboid, axis: int, eps_m: float = 1e-6) -> tuple[int, ...]:
    """Which ends (0 min, 1 max) of `c` along `axis` reach or pass the site's face on that axis."""
    sides: list[int] = []
    if c.lo[axis] <= site.lo[axis] + eps_m:
        sides.append(0)
    if c.hi[axis] >= site.hi[axis] - eps_m:
        sides.append(1)
    return tuple(sides)


def extend_out_of_site(
    c: Cuboid, site: Cuboid, length_m: float, axis: int | None = None, eps_m: float = 1e-6
) -> Cuboid:
    """Extend a continuous pipeline through the site faces it touches along its axis.

    Each end of `c` that reaches a site face along `axis` is pushed `length_m` beyond that face;
    ends inside the site are left alone.
    """
    axis = principal_axis(c) if axis is None else axis
    out = c
    for side in ends_on_site_faces(c, site, axis, eps_m):
        if side == 0:
            out = out.with_face(axis, 0, min(c.lo[axis], site.lo[axis] - length_m))
        else:
            out = out.with_face(axis, 1, max(c.hi[axis], site.hi[axis] + length_m))
    return out
