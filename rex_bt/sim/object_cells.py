"""Where an object's own cells lie in the soil grid, found once per grid and object.

The exposure shell, the close views and the exposure floor each need the box of an object's
cells; it was a search of the whole grid each time (four a run for the target). A grid's object
cells are set when it is made and never change, so the box is kept per grid (weakly: it goes
with its grid) and per object.
"""

from __future__ import annotations

import weakref

import numpy as np
import numpy.typing as npt

from rex_bt.sim.soil import SoilGrid

CellBox = tuple[npt.NDArray[np.intp], npt.NDArray[np.intp]]  # lowest and highest index, per axis
_BOXES: weakref.WeakKeyDictionary[SoilGrid, dict[int, CellBox | None]] = (
    weakref.WeakKeyDictionary())


def own_cell_box(soil: SoilGrid, object_id: int) -> CellBox | None:
    """The lowest and highest cell index on each axis of the object's cells (None: it has none).

    Args:
        soil: the soil grid.
        object_id: the object's id in the grid (1 + its index in name order).

    Returns:
        (lo, hi), read-only index vectors, inclusive; None when no cell is the object's.
    """
    boxes = _BOXES.setdefault(soil, {})
    if object_id not in boxes:
        own = np.argwhere(soil.object_id == object_id)
        box: CellBox | None = None
        if own.size:
            lo, hi = own.min(axis=0), own.max(axis=0)
            lo.flags.writeable = hi.flags.writeable = False
            box = (lo, hi)
        boxes[object_id] = box
    return boxes[object_id]
