"""The floor: the least soil and time any plan needs to expose the target (report layer only).

The narrowest vertical-walled trench that uncovers the exposure shell: over the target's length
inside the site, as wide as the shell or the narrowest non-destructive tool's element (whichever
is wider), from the surface down to the shell's bottom, without any object's cells. Its time is
that soil at the tools' rates (inside any true object's primary tolerance zone at the fastest
non-destructive tool's on the truck, the rest at the primary's), plus the fewest tool changes
any plan needs (from the scanner to each excavator the trench needs) and one scan of the site.
Computed from the truth; the supervisor never sees it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rex_bt.interface import DESTRUCTIVE_TOOLS
from rex_bt.sim.object_cells import own_cell_box
from rex_bt.sim.soil import SoilGrid
from rex_bt.world.scenario_types import BuriedObject, Tools


@dataclass(frozen=True)
class Floor:
    """The floor of one world: trench soil by tool, and the least time [m^3, %, s]."""

    volume_m3: float
    pct: float  # of the site volume [%]
    primary_m3: float  # trench soil outside every true object's primary tolerance zone
    secondary_m3: float  # trench soil inside some zone
    tool_changes: int
    scan_s: float
    time_s: float
    tool_pct: float | None = None  # the tool-aware floor: the auger's part at its width [%]


def _cells(length_m: float, resolution_m: float) -> int:
    """How many cells a length needs at least (a whole number of cells)."""
    return max(1, math.ceil(round(length_m / resolution_m, 6)))


def trench_mask(soil: SoilGrid, target_id: int, along_axis: int, width_m: float) -> np.ndarray:
    """The floor trench's soil cells: the shell's plan widened to `width_m`, surface to bottom."""
    mask = np.zeros(soil.shape, dtype=bool)
    own = own_cell_box(soil, target_id)
    if own is None:
        return mask
    lo, hi = own
    side = 1 - along_axis
    n_side = soil.shape[side]
    c_lo, c_hi = max(int(lo[side]) - 1, 0), min(int(hi[side]) + 1, n_side - 1)  # the shell
    extra = _cells(width_m, soil.resolution_m) - (c_hi - c_lo + 1)
    if extra > 0:  # widen evenly about the shell, then slide back inside the site
        c_lo -= extra // 2
        c_hi += extra - extra // 2
        shift = max(0, -c_lo) - max(0, c_hi - (n_side - 1))
        c_lo, c_hi = max(c_lo + shift, 0), min(c_hi + shift, n_side - 1)
    index: list[slice] = [slice(None)] * 3
    index[along_axis] = slice(int(lo[along_axis]), int(hi[along_axis]) + 1)
    index[side] = slice(c_lo, c_hi + 1)
    index[2] = slice(int(lo[2]), soil.shape[2])  # the shell's bottom up to the surface
    mask[tuple(index)] = True
    return mask & (soil.object_id == 0)


def scan_time_s(soil: SoilGrid, tools: Tools) -> float:
    """One scan of the site's footprint: its lanes at the sweep speed, no arm motion [s]."""
    s = tools.scanner
    length_x, width_y = soil.bounds.size[0], soil.bounds.size[1]
    lanes = max(1, math.ceil(width_y / s.head_y_m - 1e-9))
    lane_w = width_y / lanes
    return lanes * max(length_x, lane_w) / s.sweep_speed_m_s


def exposure_floor(
    soil: SoilGrid, objects: tuple[BuriedObject, ...], target: BuriedObject, tools: Tools
) -> Floor:
    """The floor of `target` among `objects` (in soil-grid id order) on this site."""
    target_id = objects.index(target) + 1
    size = target.bounds.size
    along = 0 if size[0] >= size[1] else 1  # as the exposure shell: along the longer plan edge
    gentle = [s for n, s in tools.excavators().items() if n not in DESTRUCTIVE_TOOLS]
    width = min(min(s.reach_x_m, s.reach_y_m) for s in gentle)  # a lower bound: the narrowest
    gentle_rate_m3_s = max(s.rate_m3_s for s in gentle)  # ... and the fastest
    mask = trench_mask(soil, target_id, along, width)
    in_zone = np.zeros(soil.shape, dtype=bool)
    for obj in objects:
        sl = soil.index_box(obj.bounds.inflated(tools.primary.tolerance_m))
        if sl is not None:
            in_zone[sl] = True
    cell = soil.cell_volume_m3
    total = int(np.count_nonzero(mask)) * cell
    secondary = int(np.count_nonzero(mask & in_zone)) * cell
    primary = total - secondary
    # the tool floor (issue 24): the auger cuts its part of the trench no narrower than itself,
    # so outside the zones the trench is the auger's width; the air knife takes the rest
    auger = min(tools.primary.reach_x_m, tools.primary.reach_y_m)
    wide = trench_mask(soil, target_id, along, max(width, auger))
    tool_total = int(np.count_nonzero(mask | (wide & ~in_zone))) * cell
    # a plan scans first (the scanner is fetched, not changed), then each excavator it needs
    changes = (primary > 0) + (secondary > 0)
    scan = scan_time_s(soil, tools)
    time = (primary / tools.primary.rate_m3_s + secondary / gentle_rate_m3_s
            + changes * tools.tool_change_s + scan)
    return Floor(total, 100.0 * total / soil.site_volume_m3, primary, secondary, changes, scan,
                 time, 100.0 * tool_total / soil.site_volume_m3)
