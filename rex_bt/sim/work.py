"""What one tool pass does to the ground: soil removed, objects touched, objects uncovered."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from rex_bt.interface import DESTRUCTIVE_TOOLS, Contact, Detection, Observation, ToolName
from rex_bt.sim.soil import TOOL_CODES, SoilGrid
from rex_bt.sim.truth import TrueObjects
from rex_bt.world.geometry import Cuboid

__all__ = ["DESTRUCTIVE_TOOLS", "ExposureLog", "PassResult", "execute_pass"]


@dataclass(frozen=True)
class PassResult:
    """The outcome of one completed pass."""

    removed_m3: float
    contacts: tuple[Contact, ...]
    contacted: tuple[str, ...]  # true names, for the truth metrics only
    clearance_m: float  # gap from the swept box to the closest true object [m]
    exposed: dict[int, tuple[np.ndarray, np.ndarray]]  # object id -> border cell index range


def execute_pass(soil: SoilGrid, truth: TrueObjects, tool: ToolName, swept: Cuboid) -> PassResult:
    """Remove the soil in `swept` (clipped to the site) with `tool`, never an object's cells."""
    if tool not in TOOL_CODES:
        raise ValueError(f"work passes need an excavating tool, got {tool!r}")
    clipped = swept.clipped(soil.bounds)
    clearance = truth.min_distance(swept)
    if clipped is None:
        return PassResult(0.0, (), (), clearance, {})
    contacts: list[Contact] = []
    names: list[str] = []
    cells = soil.index_ranges(clipped)  # once, for the objects, the removal and the exposure
    # most passes have no object cell within a cell of theirs: then none is met or bordered
    # (the two queries' own first test, asked once)
    near = soil.any_object_near(cells)
    for object_id in soil.objects_in_cells(cells) if near else ():
        obj = truth.by_id(int(object_id))
        # Where the tool met the object: the true overlap, else the sampled cells that met.
        region = clipped.intersection(obj.bounds) or soil.object_cell_bounds(
            clipped, int(object_id)
        )
        assert region is not None
        contacts.append(Contact(region=region, tool=tool, destructive=tool in DESTRUCTIVE_TOOLS))
        names.append(obj.name)
    removed = soil.remove_cells(cells, tool)
    exposed = soil.bordering_cells(cells) if near else {}
    return PassResult(removed, tuple(contacts), tuple(names), clearance, exposed)


class ExposureLog:
    """Exposure seen during one command, merged per object (index ranges grow to cover all)."""

    def __init__(self) -> None:
        self._ranges: dict[int, tuple[np.ndarray, np.ndarray]] = {}

    def add(self, exposed: dict[int, tuple[np.ndarray, np.ndarray]]) -> None:
        """Merge one pass's border cells."""
        for object_id, (lo, hi) in exposed.items():
            if object_id in self._ranges:
                old_lo, old_hi = self._ranges[object_id]
                lo, hi = np.minimum(old_lo, lo), np.maximum(old_hi, hi)
            self._ranges[object_id] = (lo, hi)

    def detections(self, soil: SoilGrid, view: Callable[[int], Observation] | None = None,
                   ) -> tuple[Detection, ...]:
        """One `exposure` detection per object, uncertain by half a cell (cell-centre sampling).

        `view(object_id)` gives the close view of each (`sim.close_view`), when there is one.
        """
        return tuple(
            Detection(
                bounds=soil.cells_to_box(lo, hi),
                uncertainty_m=0.5 * soil.resolution_m,
                source="exposure",
                observed=view(object_id) if view is not None else None,
            )
            for object_id, (lo, hi) in sorted(self._ranges.items())
        )
