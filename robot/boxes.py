"""Axis-aligned boxes in the site frame, box subtraction, and the soil left around a site.

Soil is a slab around the site minus the free boxes (what is excavated so far plus the pass
being planned). Callers pass a growing list of free boxes, so a `SoilCache` keeps the pieces per
prefix and subtracts only the boxes past the longest prefix it has seen.
"""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Generic, TypeVar

import numpy as np

from robot.box_slabs import slabs_around

Vec3 = tuple[float, float, float]
SOIL_APRON_M = 10.0  # how far beyond the site the soil slab extends (all of it is soil)
SOIL_PREFIXES = 256  # free-space prefixes a SoilCache keeps (least recently used dropped)

K = TypeVar("K")
V = TypeVar("V")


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
        sx, sy, sz = (max(h - lo, 0.0) for lo, h in zip(self.lo, self.hi, strict=True))
        return float(sx * sy * sz)  # = np.prod(np.clip(self.size, 0, None)), same rounding


def subtract(a: Box, b: Box) -> list[Box]:
    """Subtract b from a, giving up to six disjoint boxes (slabs along x, then y, then z).

    Args:
        a: the box cut from.
        b: the box cut out (it may reach beyond a).

    Returns:
        The pieces of a outside b, each named as a; `[a]` itself when they do not overlap.
    """
    alo, ahi, cut_lo, cut_hi = a.lo, a.hi, b.lo, b.hi
    # Apart along x, y or z: the overlap below is empty there (max(l1, l2) >= min(h1, h2) is
    # some l >= some h). Most soil pieces are apart from the box cut, so this is asked first.
    for i in (0, 1, 2):
        if alo[i] >= cut_hi[i] or cut_lo[i] >= ahi[i] or alo[i] >= ahi[i] or cut_lo[i] >= cut_hi[i]:
            return [a]
    blo = (max(alo[0], cut_lo[0]), max(alo[1], cut_lo[1]), max(alo[2], cut_lo[2]))
    bhi = (min(ahi[0], cut_hi[0]), min(ahi[1], cut_hi[1]), min(ahi[2], cut_hi[2]))
    if blo[0] >= bhi[0] or blo[1] >= bhi[1] or blo[2] >= bhi[2]:
        return [a]
    return [Box(lo, hi, a.name) for lo, hi in slabs_around(alo, ahi, blo, bhi)]


class Lru(Generic[K, V]):
    """A small least-recently-used map: `get` refreshes a key; `put` drops the oldest."""

    def __init__(self, size: int) -> None:
        self.size = size
        self._items: OrderedDict[K, V] = OrderedDict()

    def get(self, key: K) -> V | None:
        """The value of key (now the most recent), or None.

        Args:
            key: the key.

        Returns:
            Its value, or None when absent.
        """
        value = self._items.get(key)
        if value is not None:
            self._items.move_to_end(key)
        return value

    def put(self, key: K, value: V) -> V:
        """Store value under key and return it.

        Args:
            key: the key.
            value: its value.

        Returns:
            `value`.
        """
        self._items[key] = value
        self._items.move_to_end(key)
        while len(self._items) > self.size:
            self._items.popitem(last=False)
        return value

    def get_or_make(self, key: K, make: Callable[[], V]) -> V:
        """The value of key, made and stored when absent.

        Args:
            key: the key.
            make: makes the value when key is absent.

        Returns:
            The stored or newly made value.
        """
        value = self.get(key)
        return self.put(key, make()) if value is None else value

    def __contains__(self, key: K) -> bool:
        return key in self._items


SoilCache = Lru[tuple[Box, tuple[Box, ...]], tuple[Box, ...]]


def soil_boxes(
    site: Box, free_space: Sequence[Box], cache: SoilCache | None = None
) -> tuple[Box, ...]:
    """Unexcavated soil: everything below z = 0 near the site, minus the free boxes.

    With a cache, only the free boxes past the longest cached prefix are subtracted. Dropping
    empty pieces after each box gives the same pieces as dropping them at the end (a piece of
    an empty box is empty).

    Args:
        site: the site box [m].
        free_space: the boxes excavated, in the order they were.
        cache: the soil of earlier prefixes of `free_space` (None: a cache for this call).

    Returns:
        The soil as disjoint boxes of volume above 1e-12 m^3.
    """
    free_space = tuple(free_space)
    cache = cache if cache is not None else SoilCache(len(free_space) + 1)
    start = len(free_space)
    found: tuple[Box, ...] | None = None
    while start >= 0:  # one look-up a prefix (`get` refreshes only the one found, as before)
        found = cache.get((site, free_space[:start]))
        if found is not None:
            break
        start -= 1
    if found is not None:
        pieces = found
    else:
        slab = Box(
            (site.lo[0] - SOIL_APRON_M, site.lo[1] - SOIL_APRON_M, site.lo[2] - SOIL_APRON_M),
            (site.hi[0] + SOIL_APRON_M, site.hi[1] + SOIL_APRON_M, 0.0),
            "soil",
        )
        pieces = cache.put((site, ()), tuple(p for p in (slab,) if p.volume_m3 > 1e-12))
        start = 0
    for k in range(start, len(free_space)):
        free = free_space[k]
        cut: list[Box] = []
        for piece in pieces:
            parts = subtract(piece, free)
            if parts and parts[0] is piece:  # untouched: kept (it passed the volume test)
                cut.append(piece)
            else:
                cut.extend(p for p in parts if p.volume_m3 > 1e-12)
        pieces = cache.put((site, free_space[: k + 1]), tuple(cut))
    return pieces
