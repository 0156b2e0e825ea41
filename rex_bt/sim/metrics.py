"""Truth metrics for the report (never for the supervisor's decisions): shell, gas, totals."""

from __future__ import annotations

import math
import weakref
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from rex_bt.sim.floor import Floor
from rex_bt.sim.object_cells import own_cell_box
from rex_bt.sim.soil import SoilGrid
from rex_bt.world.scenario_types import BuriedObject

GAS_PEAK_PPM = 5000.0  # a struck gas line floods the trench well above the 1000 ppm alarm
GAS_DECAY_S = 1800.0  # e-folding time of the reading once the line is shut off [s]


@dataclass(frozen=True)
class FirstStrike:
    """The run's first strike, as the ground knows it: the true object and when [s]."""

    name: str
    at_s: float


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
    first_strike: FirstStrike | None = None


def shell_mask(soil: SoilGrid, bounds_size: tuple[float, float, float], object_id: int,
               ) -> tuple[npt.NDArray[np.bool_], int, tuple[int, int]]:
    """An object's exposure shell: the one-cell layer on its top and its two long side faces.

    Returns the mask (cells other objects fill left out: they cannot be cleared), the axis it
    runs along (the longer plan edge) and the range of its own cells' indices along that axis.
    """
    mask, axis, along, _ = _shell_parts(soil, bounds_size, object_id)
    return mask, axis, along


def _shell_parts(soil: SoilGrid, bounds_size: tuple[float, float, float], object_id: int,
                 ) -> tuple[npt.NDArray[np.bool_], int, tuple[int, int], tuple[slice, ...]]:
    """`shell_mask`, and a box of cells holding every cell of the shell (its three slabs)."""
    occupied = soil.object_id
    own = own_cell_box(soil, object_id)
    mask = np.zeros(soil.shape, dtype=bool)
    axis = 0 if bounds_size[0] >= bounds_size[1] else 1  # a pipe runs along its longer plan edge
    if own is None:
        return mask, axis, (0, -1), ()
    lo, hi = own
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
    mask &= occupied == 0
    box = [slice(0, 0)] * 3
    box[axis] = slice(int(lo[axis]), int(hi[axis]) + 1)
    box[side] = slice(max(int(lo[side]) - 1, 0), min(int(hi[side]) + 2, soil.shape[side]))
    box[2] = slice(int(lo[2]), min(int(hi[2]) + 2, soil.shape[2]))
    return mask, axis, (int(lo[axis]), int(hi[axis])), tuple(box)


_Shell = tuple[npt.NDArray[np.bool_], int, tuple[int, int], tuple[slice, ...]]
# per soil grid: its objects' cells never change (set when it is made), so neither do their shells
_SHELLS: weakref.WeakKeyDictionary[SoilGrid, dict[tuple[int, int], _Shell]] = (
    weakref.WeakKeyDictionary())


def _shell(soil: SoilGrid, bounds_size: tuple[float, float, float], object_id: int) -> _Shell:
    """`_shell_parts` (the mask read-only), kept per soil grid and object.

    Every close view of an object asks for its shell; it was a search of the whole grid each.
    """
    axis = 0 if bounds_size[0] >= bounds_size[1] else 1
    shells = _SHELLS.setdefault(soil, {})
    key = (object_id, axis)
    if key not in shells:
        mask, axis, along, box = _shell_parts(soil, bounds_size, object_id)
        mask.flags.writeable = False
        shells[key] = (mask, axis, along, box)
    return shells[key]


class ExposureShell:
    """The target's exposure shell (`shell_mask`), and the share of it cleared."""

    def __init__(self, soil: SoilGrid, target: BuriedObject, target_id: int):
        mask = _shell(soil, target.bounds.size, target_id)[0]  # = shell_mask's, kept
        self.cells: tuple[npt.NDArray[np.intp], ...] = tuple(np.nonzero(mask))
        self.count = int(self.cells[0].size)

    def cleared_pct(self, soil: SoilGrid) -> float:
        """Share of the shell's cells removed [%] (0 when the shell is empty)."""
        if self.count == 0:
            return 0.0
        return 100.0 * int(np.count_nonzero(soil.removed_by[self.cells])) / self.count


def bare_cells(soil: SoilGrid, bounds_size: tuple[float, float, float], object_id: int,
               ) -> tuple[int, list[tuple[int, int]]]:
    """The runs of cell indices along an object's axis where its whole shell slice is cleared.

    A slice with no shell cell (other objects all round it) counts as bare, as the exposed
    share leaves such cells out. Returns the axis and inclusive index runs.
    """
    mask, axis, (lo, hi), box = _shell(soil, bounds_size, object_id)
    if hi < lo:
        return axis, []
    others = tuple(k for k in range(3) if k != axis)
    # only the shell's box is read (lo..hi along the axis): no shell cell lies outside it
    covered = mask[box] & (soil.removed_by[box] == 0)  # shell cells still under soil
    still = covered.any(axis=others)
    runs: list[tuple[int, int]] = []
    start: int | None = None
    for k, buried in enumerate(still.tolist()):
        if not buried and start is None:
            start = lo + k
        elif buried and start is not None:
            runs.append((start, lo + k - 1))
            start = None
    if start is not None:
        runs.append((start, hi))
    return axis, runs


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
