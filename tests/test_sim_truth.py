"""The true objects: ids in name order, and the closest gap from a box, as `Cuboid` measures it."""

from __future__ import annotations

import numpy as np

from rex_bt.sim.truth import TrueObjects
from rex_bt.world.geometry import Cuboid
from rex_bt.world.scenario_types import BuriedObject


def test_min_distance_is_cuboid_distance_bit_for_bit() -> None:
    """Over random boxes and objects, `min_distance` is the least `distance_to`, to the bit.

    It runs for every pass with the distance's arithmetic written out; a drift in the order of
    the sums would move the primary's reported clearance.
    """
    rng = np.random.default_rng(3)
    for trial in range(200):
        objects = []
        for k in range(int(rng.integers(0, 5))):
            lo = rng.uniform(-2.0, 2.0, 3)
            hi = lo + rng.uniform(0.0, 1.0, 3)
            objects.append(BuriedObject(f"o{k}", "obstruction", "steel",
                                        Cuboid(tuple(lo), tuple(hi)),  # type: ignore[arg-type]
                                        preplanned=False, map_uncertainty_m=0.0))
        truth = TrueObjects(tuple(objects))
        lo = rng.uniform(-2.0, 2.0, 3)
        box = Cuboid(tuple(lo), tuple(lo + rng.uniform(0.0, 1.0, 3)))  # type: ignore[arg-type]
        want = min((box.distance_to(o.bounds) for o in truth.objects), default=float("inf"))
        got = truth.min_distance(box)
        assert got.hex() == want.hex(), trial
