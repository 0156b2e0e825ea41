"""The soil as an occupancy grid over the site, sampled at cell centres [m, site frame].

Cell (i, j, k) covers `origin + (i, j, k) * resolution` to one resolution further; it belongs to a
box when its centre lies in the box (half-open, so adjacent boxes never share a cell). Each cell
holds the tool that removed it (0 none, else its `TOOL_CODES`: 1 primary, 2 secondary, ...) and
the true object occupying it (0 none, else 1 + the object's index in name order); object cells
are never removed.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from rex_bt.sim.errors import SimulationError
from rex_bt.world.geometry import Cuboid
from rex_bt.world.scenario_types import BuriedObject
from robot.tools.registry import REMOVED_BY_CODE

TOOL_CODES: dict[str, int] = dict(REMOVED_BY_CODE)  # excavator -> its code (the registry's)
IndexBox = tuple[slice, slice, slice]
CellRanges = tuple[tuple[int, int], tuple[int, int], tuple[int, int]]  # [start, stop) per axis


class SoilGrid:
    """Occupancy of the site: which cells are soil, removed (by which tool) or object."""

    def __init__(self, site_bounds: Cuboid, resolution_m: float, objects: tuple[BuriedObject, ...]):
        if not resolution_m > 0.0:
            raise SimulationError(f"soil resolution must be > 0 m, got {resolution_m}")
        self.resolution_m = float(resolution_m)
        self.origin_m = site_bounds.lo
        self.bounds = site_bounds
        # round() first: 1.524 / 0.0254 is 59.99999..., which is 60 cells, not 59.
        self.shape = tuple(max(1, math.floor(round(s / resolution_m, 6))) for s in site_bounds.size)
        self.cell_volume_m3 = self.resolution_m**3
        self._removed_by = np.zeros(self.shape, dtype=np.uint8)
        self._object_id = np.zeros(self.shape, dtype=np.int16)
        self._removed_cells = dict.fromkeys(TOOL_CODES.values(), 0)
        for index, obj in enumerate(objects):
            sl = self.index_box(obj.bounds)
            if sl is not None:
                self._object_id[sl] = index + 1

    # --- geometry -----------------------------------------------------------------------------

    def _axis_range(self, axis: int, lo_m: float, hi_m: float) -> tuple[int, int]:
        """Cells [start, stop) on `axis` whose centres lie in [lo_m, hi_m)."""
        o, r, n = self.origin_m[axis], self.resolution_m, self.shape[axis]
        start = math.ceil((lo_m - o) / r - 0.5)
        stop = math.ceil((hi_m - o) / r - 0.5)
        return min(max(start, 0), n), min(max(stop, 0), n)

    def index_box(self, box: Cuboid, grow_cells: int = 0) -> IndexBox | None:
        """Return the cells of `box` grown by `grow_cells` per side, as slices; None if empty."""
        ranges = self.index_ranges(box)
        return None if ranges is None else self.grown(ranges, grow_cells)

    def index_ranges(self, box: Cuboid) -> CellRanges | None:
        """The cells [start, stop) of `box` on each axis; None if it holds no cell centre.

        A pass reads its box's cells three times (objects, removal, exposure): it computes
        these once (`execute_pass`).
        """
        ranges = []
        for axis in range(3):
            start, stop = self._axis_range(axis, box.lo[axis], box.hi[axis])
            if stop <= start:
                return None
            ranges.append((start, stop))
        return ranges[0], ranges[1], ranges[2]

    def grown(self, ranges: CellRanges, grow_cells: int = 0) -> IndexBox:
        """The slices of cell ranges grown by `grow_cells` per side, within the grid."""
        (x0, x1), (y0, y1), (z0, z1) = ranges
        nx, ny, nz = self.shape
        g = grow_cells
        return (slice(max(x0 - g, 0), min(x1 + g, nx)), slice(max(y0 - g, 0), min(y1 + g, ny)),
                slice(max(z0 - g, 0), min(z1 + g, nz)))

    def cells_to_box(self, lo_idx: npt.ArrayLike, hi_idx: npt.ArrayLike) -> Cuboid:
        """Return the cuboid covered by cells `lo_idx` .. `hi_idx` inclusive [m]."""
        lo = np.asarray(lo_idx, dtype=float)
        hi = np.asarray(hi_idx, dtype=float) + 1.0
        o, r = self.origin_m, self.resolution_m
        return Cuboid(
            (o[0] + lo[0] * r, o[1] + lo[1] * r, o[2] + lo[2] * r),
            (o[0] + hi[0] * r, o[1] + hi[1] * r, o[2] + hi[2] * r),
        )

    # --- mutation -----------------------------------------------------------------------------

    def remove(self, box: Cuboid, tool: str) -> float:
        """Remove the soil whose cell centres lie in `box` with `tool`; the volume removed [m^3]."""
        if tool not in TOOL_CODES:
            raise SimulationError(f"tool must be one of {sorted(TOOL_CODES)}, got {tool!r}")
        return self.remove_cells(self.index_ranges(box), tool)

    def remove_cells(self, ranges: CellRanges | None, tool: str) -> float:
        """`remove` of the cells `index_ranges` gave (None: no cell) [m^3]."""
        code = TOOL_CODES.get(tool)
        if code is None:
            raise SimulationError(f"tool must be one of {sorted(TOOL_CODES)}, got {tool!r}")
        if ranges is None:
            return 0.0
        sl = self.grown(ranges)
        sub = self._removed_by[sl]  # a view: writing it writes the grid
        soil = (sub == 0) & (self._object_id[sl] == 0)
        count = int(np.count_nonzero(soil))
        sub[soil] = code
        self._removed_cells[code] += count
        return count * self.cell_volume_m3

    # --- queries ------------------------------------------------------------------------------

    def is_free(self, box: Cuboid) -> bool:
        """Tell whether no soil is left in `box` (only removed or object cells; empty box too)."""
        sl = self.index_box(box)
        if sl is None:
            return True
        return not bool(np.any((self._removed_by[sl] == 0) & (self._object_id[sl] == 0)))

    def object_cells_in(self, box: Cuboid) -> npt.NDArray[np.int16]:
        """Return the object ids present in `box`'s cells (sorted, without 0)."""
        return self.objects_in_cells(self.index_ranges(box))

    def any_object_near(self, ranges: CellRanges | None) -> bool:
        """Whether an object cell lies within one cell of the cells `index_ranges` gave.

        False means `objects_in_cells` and `bordering_cells` of them are empty.
        """
        return ranges is not None and bool(self._object_id[self.grown(ranges, 1)].any())

    def objects_in_cells(self, ranges: CellRanges | None) -> npt.NDArray[np.int16]:
        """`object_cells_in` of the cells `index_ranges` gave (None: no cell)."""
        if ranges is None:
            return np.zeros(0, dtype=np.int16)
        cells = self._object_id[self.grown(ranges)]
        if not cells.any():  # most passes miss every object: no sort of the whole box
            return np.zeros(0, dtype=np.int16)
        ids = _ids_present(cells)
        return ids[ids > 0]

    def object_cell_bounds(self, box: Cuboid, object_id: int) -> Cuboid | None:
        """Bounding box of object `object_id`'s cells inside `box`, or None."""
        sl = self.index_box(box)
        if sl is None:
            return None
        idx = np.argwhere(self._object_id[sl] == object_id)
        if idx.size == 0:
            return None
        offset = np.array([s.start for s in sl])
        return self.cells_to_box(idx.min(axis=0) + offset, idx.max(axis=0) + offset)

    def bordering_object_cells(self, box: Cuboid) -> dict[int, tuple[np.ndarray, np.ndarray]]:
        """Object cells within one cell of `box` that face a removed cell: id -> (lo, hi) indices.

        Only a neighbourhood of `box` is looked at, so a pass costs what its size costs.
        """
        return self.bordering_cells(self.index_ranges(box))

    def bordering_cells(self, ranges: CellRanges | None,
                        ) -> dict[int, tuple[np.ndarray, np.ndarray]]:
        """`bordering_object_cells` of the cells `index_ranges` gave (None: no cell)."""
        if ranges is None:
            return {}
        inner = self.grown(ranges, 1)
        if not self._object_id[inner].any():  # no object cell within one cell: none borders
            return {}
        outer = self.grown(ranges, 2)
        obj = self._object_id[outer]
        removed = self._removed_by[outer] > 0
        near = np.zeros_like(removed)
        # A cell borders removed soil when any of its six face neighbours is removed.
        near[1:, :, :] |= removed[:-1, :, :]
        near[:-1, :, :] |= removed[1:, :, :]
        near[:, 1:, :] |= removed[:, :-1, :]
        near[:, :-1, :] |= removed[:, 1:, :]
        near[:, :, 1:] |= removed[:, :, :-1]
        near[:, :, :-1] |= removed[:, :, 1:]
        border = np.where(near, obj, 0)
        # Keep only cells within one cell of the box: the outer ring saw half its neighbours.
        mask = np.zeros_like(removed)
        mask[
            tuple(
                slice(i.start - o.start, i.stop - o.start)
                for i, o in zip(inner, outer, strict=True)
            )
        ] = True
        border[~mask] = 0
        offset = np.array([s.start for s in outer])
        out: dict[int, tuple[np.ndarray, np.ndarray]] = {}
        for object_id in _ids_present(border):
            if object_id == 0:
                continue
            idx = np.argwhere(border == object_id)
            out[int(object_id)] = (idx.min(axis=0) + offset, idx.max(axis=0) + offset)
        return out

    @property
    def site_volume_m3(self) -> float:
        """Volume of the gridded site [m^3]."""
        return float(np.prod(self.shape)) * self.cell_volume_m3

    @property
    def excavated_m3(self) -> float:
        """Soil removed by all tools [m^3]."""
        return sum(self._removed_cells.values()) * self.cell_volume_m3

    def excavated_m3_by_tool(self) -> dict[str, float]:
        """Soil removed per tool name [m^3]."""
        return {
            name: self._removed_cells[c] * self.cell_volume_m3 for name, c in TOOL_CODES.items()
        }

    @property
    def removed_mask(self) -> npt.NDArray[np.bool_]:
        """True where soil was removed, indexed [i, j, k] (a fresh array)."""
        return self._removed_by > 0

    @property
    def removed_by(self) -> npt.NDArray[np.uint8]:
        """Read-only view: 0 present or object, 1 primary, 2 secondary."""
        view = self._removed_by.view()
        view.flags.writeable = False
        return view

    @property
    def object_id(self) -> npt.NDArray[np.int16]:
        """Read-only view: 0 soil, else 1 + the object's index in name order."""
        view = self._object_id.view()
        view.flags.writeable = False
        return view


def _ids_present(cells: npt.NDArray[np.int16]) -> npt.NDArray[np.int16]:
    """The object ids (0: none) that occur in `cells`, ascending: `np.unique`'s answer.

    Counted, not sorted: numpy's `unique` imports `numpy.ma` on its first call (6 ms of every
    run's start-up), and a count of a few small ids is cheaper than a sort of the cells.
    """
    return np.flatnonzero(np.bincount(cells.ravel())).astype(np.int16)
