"""What planning keeps per arm between calls, held on the arm instead of in module caches.

As pink keeps its state on its Configuration: the IK solver, each tool's collision geometry
arrays, the soil pieces per free-space prefix and their culling arrays, and the joint radii
that bound how far a leg moves the arm.

Everything here is a pure function of the arm and its inputs, memoised: a fresh context gives
the same answers, only slower.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TypeVar

import numpy as np

from robot.boxes import SOIL_PREFIXES, Lru, SoilCache

T = TypeVar("T")

JOINT_RADII = 512  # configurations whose joint radii are kept (legs share their ends)


class ArmContext:
    """Per-arm planning state; one per RexArm (`arm.context`), not thread-safe like the arm."""

    def __init__(self) -> None:
        self.soil: SoilCache = SoilCache(SOIL_PREFIXES)
        # the IK solver, the tools' geometry, the soil's culling arrays: one of each kind, made
        # by the module that owns the kind (this one names none of them: no import cycle)
        self._made: dict[type, object] = {}
        # tool point's distance from each revolute joint, by (tool, q bytes): robot.motion
        self.joint_radii: Lru[tuple[str, bytes], np.ndarray] = Lru(JOINT_RADII)

    def made(self, kind: type[T], make: Callable[[], T]) -> T:
        """The arm's one object of `kind`, made by `make` on first use.

        Args:
            kind: the class of the object (its key here).
            make: builds it.

        Returns:
            The object, the same on every later call.
        """
        found = self._made.get(kind)
        if not isinstance(found, kind):
            found = self._made[kind] = make()
        return found
