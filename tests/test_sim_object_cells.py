"""Tests for rex_bt.sim.object_cells: an object's cell box, found once per grid and object."""

from __future__ import annotations

import numpy as np
import pytest
from sim_fixtures import paper_example

from rex_bt.sim import object_cells
from rex_bt.sim.object_cells import own_cell_box
from rex_bt.sim.soil import SoilGrid
from rex_bt.sim.truth import TrueObjects


def _grid() -> SoilGrid:
    scenario = paper_example()
    return SoilGrid(scenario.site.bounds, scenario.soil_resolution_m,
                    TrueObjects(scenario.objects).objects)


def test_the_box_is_the_object_cells_bounds_and_is_kept(monkeypatch: pytest.MonkeyPatch) -> None:
    """Each object's box is its cells' lowest and highest index; a second ask searches nothing."""
    soil = _grid()
    for object_id in (1, 2):
        own = np.argwhere(soil.object_id == object_id)
        box = own_cell_box(soil, object_id)
        assert box is not None
        assert box[0].tolist() == own.min(axis=0).tolist()
        assert box[1].tolist() == own.max(axis=0).tolist()
        assert not box[0].flags.writeable
    monkeypatch.setattr(object_cells.np, "argwhere", None)  # a new search would fail
    assert own_cell_box(soil, 1) is not None


def test_an_object_without_cells_has_no_box() -> None:
    """An id no cell carries gives None, and another grid keeps its own boxes."""
    soil = _grid()
    assert own_cell_box(soil, 9) is None
    assert own_cell_box(_grid(), 1) is not None
