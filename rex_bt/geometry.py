"""Axis-aligned cuboids in the paper's face representation, in the site frame [m].

The site frame is z-up with its origin at a surface corner of the site; soil occupies z <= 0.
"""

from __future__ import annotations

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
        for axis, a, b in zip(AXES, self.lo, self.hi, strict=True):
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
        """True when any edge is shorter than `eps_m` (zero volume, SELP step 5)."""
        return min(self.size) <= eps_m

    def intersection(self, other: Cuboid) -> Cuboid | None:
        """The common volume, or None when they do not overlap with positive volume."""
        lo = (max(self.lo[0], other.lo[0]), max(self.lo[1], other.lo[1]), max(self.lo[2], other.lo[2]))
        hi = (min(self.hi[0], other.hi[0]), min(self.hi[1], other.hi[1]), min(self.hi[2], other.hi[2]))
        if any(h - lo_ <= EPS_M for lo_, h in zip(lo, hi, strict=True)):
            return None
        return Cuboid(lo, hi)

    def overlaps(self, other: Cuboid) -> bool:
        """True when the two share positive volume (touching faces do not overlap)."""
        return self.intersection(other) is not None

    def contains(self, other: Cuboid, eps_m: float = EPS_M) -> bool:
        """True when `other` lies wholly inside this cuboid."""
        return all(
            a - eps_m <= c and d <= b + eps_m
            for a, b, c, d in zip(self.lo, self.hi, other.lo, other.hi, strict=True)
        )

    def contains_point(self, p: Iterable[float], eps_m: float = EPS_M) -> bool:
        """True when point `p` [m] is inside or on the boundary."""
        return all(
            a - eps_m <= v <= b + eps_m for a, b, v in zip(self.lo, self.hi, tuple(p), strict=True)
        )

    def inflated(self, margin_m: float) -> Cuboid:
        """Grown by `margin_m` on every face (negative shrinks, never past the centre)."""
        c = self.center
        lo = tuple(min(a - margin_m, m) for a, m in zip(self.lo, c, strict=True))
        hi = tuple(max(b + margin_m, m) for b, m in zip(self.hi, c, strict=True))
        return Cuboid(lo, hi)  # type: ignore[arg-type]

    def clipped(self, bounds: Cuboid) -> Cuboid | None:
        """The part inside `bounds`, or None when nothing is left."""
        return self.intersection(bounds)

    def distance_to(self, other: Cuboid) -> float:
        """Euclidean gap between the two boxes [m]; 0 when they touch or overlap."""
        gaps = [
            max(other.lo[i] - self.hi[i], self.lo[i] - other.hi[i], 0.0) for i in range(3)
        ]
        return float(sum(g * g for g in gaps) ** 0.5)

    def with_face(self, axis: int, side: int, value: float) -> Cuboid:
        """A copy with one face moved: `side` 0 sets min, 1 sets max of `axis` (0, 1, 2)."""
        lo, hi = list(self.lo), list(self.hi)
        (lo if side == 0 else hi)[axis] = value
        return Cuboid((lo[0], lo[1], lo[2]), (hi[0], hi[1], hi[2]))

    def as_dict(self) -> dict[str, float]:
        """Face values keyed like the paper's working memory (`min_x` ... `max_z`), in metres."""
        out: dict[str, float] = {}
        for i, axis in enumerate(AXES):
            out[f"min_{axis}"] = round(self.lo[i], 6)
            out[f"max_{axis}"] = round(self.hi[i], 6)
        return out
