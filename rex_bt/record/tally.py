"""The supervisor's own work, counted: geometric clips and internal object extensions."""

from __future__ import annotations

from dataclasses import dataclass

from rex_bt.world.geometry import Cuboid


@dataclass
class Tally:
    """Counts every clip the supervisor performs and every time it extends an object."""

    clips: int = 0
    extensions: int = 0

    def clip(self, volume: Cuboid, against: Cuboid) -> Cuboid | None:
        """One clip operation: the part of `volume` inside `against`."""
        self.clips += 1
        return volume.intersection(against)

    def hits(self, volume: Cuboid, against: Cuboid) -> bool:
        """One clip operation used as an overlap test."""
        return self.clip(volume, against) is not None
