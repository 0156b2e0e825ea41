"""Where the scans looked: what the strike-risk model needs of each scan (issue 29)."""

from __future__ import annotations

from dataclasses import dataclass

from rex_bt.world.geometry import Cuboid


@dataclass(frozen=True)
class Look:
    """One scan as it was made: its footprint, the array's height and the sensors that worked."""

    footprint: Cuboid
    sensor_z_m: float
    sensors: tuple[str, ...]
