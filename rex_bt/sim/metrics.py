"""Truth metrics for the report (never for the supervisor's decisions): shell, gas, totals."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from rex_bt.sim.floor import Floor
from rex_bt.sim.soil import SoilGrid
from rex_bt.world.scenario_types import BuriedObject

GAS_PEAK_PPM = 5000.0  # a struck gas line floods the trench well above the 1000 ppm alarm
GAS_DECAY_S = 1800.0  # e-folding time of the reading once the line is shut off [s]


@dataclass(frozen=True)
class GroundMetrics:
    """What really happened to the ground so far."""

    excavated_pct: float  # removed / site volume [%]
    primary_pct: float  # primary-removed / all removed [%]
    removed_m3_by_tool: dict[str, float]
    strikes: int  # primary passes that contacted a true object
    strikes_by_object: dict[str, int]
    min_primary_clearance_m: float  # closest primary swept box to any true object [m]; inf if none
    target_exposed_pct: float  # share of the target's exposure shell cleared [%]
    gas_ppm: float
    sim_time_s: float
    floor: Floor | None = None  # the least soil and time any plan needs (sim/floor.py)
    strikes_by_cause: dict[str, int] = field(default_factory=dict)  # planner/misplaced/undetected


class ExposureShell:
    """The one-cell layer on the target's top and its two long side faces, inside the site."""

    def __init__(self, soil: SoilGrid, target: BuriedObject, target_id: int):
        occupied = soil.object_id
        own = np.argwhere(occupied == target_id)
        mask = np.zeros(soil.shape, dtype=bool)
        if own.size:
            lo, hi = own.min(axis=0), own.max(axis=0)
            size = target.bounds.size
            axis = 0 if size[0] >= size[1] else 1  # the pipe runs along the longer plan edge
            side = 1 - axis
            along = slice(lo[axis], hi[axis] + 1)
            across = slice(lo[side], hi[side] + 1)
            height = slice(lo[2], hi[2] + 1)
            top = hi[2] + 1

            def put(a: slice | int, s: slice | int, z: slice | int) -> None:
                index: list[slice | int] = [0, 0, z]
                index[axis], index[side] = a, s
                mask[tuple(index)] = True

            if top < soil.shape[2]:
                put(along, across, top)
            if lo[side] - 1 >= 0:
                put(along, lo[side] - 1, height)
            if hi[side] + 1 < soil.shape[side]:
                put(along, hi[side] + 1, height)
        mask &= occupied == 0  # cells other objects fill cannot be cleared
        self.cells: tuple[npt.NDArray[np.intp], ...] = tuple(np.nonzero(mask))
        self.count = int(self.cells[0].size)

    def cleared_pct(self, soil: SoilGrid) -> float:
        """Share of the shell's cells removed [%] (0 when the shell is empty)."""
        if self.count == 0:
            return 0.0
        return 100.0 * int(np.count_nonzero(soil.removed_by[self.cells])) / self.count


class GasModel:
    """A gas reading: each strike on a gas-carrying object adds a decaying plume."""

    def __init__(self) -> None:
        self._leaks_at_s: list[float] = []
        self._peaks_ppm: list[float] = []  # one per leak, in the same order

    def strike(self, at_s: float, peak_ppm: float = GAS_PEAK_PPM) -> None:
        """Record a gas line struck at simulated time `at_s` [s], reading `peak_ppm` at first."""
        self._leaks_at_s.append(at_s)
        self._peaks_ppm.append(peak_ppm)

    def ppm(self, now_s: float) -> float:
        """Return the reading at `now_s` [ppm]."""
        return float(
            sum(
                peak * math.exp(-(now_s - t) / GAS_DECAY_S)
                for t, peak in zip(self._leaks_at_s, self._peaks_ppm, strict=True)
                if t <= now_s
            )
        )
