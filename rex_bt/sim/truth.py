"""The true buried objects, in a fixed order (by name) so noise and ids are reproducible."""

from __future__ import annotations

from rex_bt.world.geometry import Cuboid
from rex_bt.world.scenario_types import BuriedObject


class TrueObjects:
    """The scenario's objects sorted by name; object id `k + 1` is `objects[k]` in the soil grid."""

    def __init__(self, objects: tuple[BuriedObject, ...]):
        self.objects: tuple[BuriedObject, ...] = tuple(sorted(objects, key=lambda o: o.name))
        names = [o.name for o in self.objects]
        if len(set(names)) != len(names):
            raise ValueError(f"object names must be unique, got {names}")

    def by_id(self, object_id: int) -> BuriedObject:
        """Return the object with soil-grid id `object_id` (1-based)."""
        return self.objects[object_id - 1]

    def intersecting(self, box: Cuboid) -> tuple[BuriedObject, ...]:
        """Objects sharing positive volume with `box`."""
        return tuple(o for o in self.objects if o.bounds.overlaps(box))

    def distances(self, box: Cuboid) -> dict[str, float]:
        """Box-to-box gap from `box` to each object [m] (0 when touching or overlapping)."""
        return {o.name: box.distance_to(o.bounds) for o in self.objects}

    def min_distance(self, box: Cuboid) -> float:
        """Closest gap from `box` to any object [m]; inf when there are none.

        `Cuboid.distance_to` from `box` to each, with its arithmetic written out (it runs for
        every pass): the same gaps, squares and sum in the same order, so the same bits.
        """
        (lx, ly, lz), (hx, hy, hz) = box.lo, box.hi
        best: float | None = None
        for obj in self.objects:
            (ox, oy, oz), (px, py, pz) = obj.bounds.lo, obj.bounds.hi
            gx, gy, gz = (max(ox - hx, lx - px, 0.0), max(oy - hy, ly - py, 0.0),
                          max(oz - hz, lz - pz, 0.0))
            gap = float((gx * gx + gy * gy + gz * gz) ** 0.5)
            if best is None or gap < best:
                best = gap
        return float("inf") if best is None else best
