"""Soil accounting on the occupancy grid."""

from __future__ import annotations

import numpy as np
import pytest
from sim_fixtures import FT, IN, paper_example

from rex_bt.sim.errors import SimulationError
from rex_bt.sim.soil import TOOL_CODES, SoilGrid
from rex_bt.sim.truth import TrueObjects
from rex_bt.world.geometry import Cuboid


def grid() -> SoilGrid:
    """Build the paper example's grid (1 in cells)."""
    scenario = paper_example()
    return SoilGrid(
        scenario.site.bounds, scenario.soil_resolution_m, TrueObjects(scenario.objects).objects
    )


def test_grid_shape_and_object_cells() -> None:
    """A 5 ft cube at 1 in is 60^3 cells and each 4 in pipe fills 16 cells per inch of length."""
    soil = grid()
    assert soil.shape == (60, 60, 60)
    assert np.count_nonzero(soil.object_id) == 2 * 16 * 60
    assert soil.site_volume_m3 == pytest.approx((5 * FT) ** 3)


def test_removed_volume_is_swept_minus_object_cells() -> None:
    """Removing a box through the obstruction removes exactly its cells minus the pipe's."""
    soil = grid()
    # 12 in cube of cells; the 4 in obstruction crosses it along y.
    box = Cuboid((24 * IN, 0.0, -36 * IN), (36 * IN, 12 * IN, -24 * IN))
    removed = soil.remove(box, "primary")
    cells = 12 * 12 * 12 - 4 * 4 * 12
    assert removed == cells * soil.cell_volume_m3
    assert soil.excavated_m3 == removed
    assert np.count_nonzero(soil.removed_mask) == cells


def test_removing_twice_removes_nothing_more() -> None:
    """The second removal of the same box removes nothing and keeps the first tool's mark."""
    soil = grid()
    box = Cuboid((0.0, 0.0, -6 * IN), (1.0, 1.0, 0.0))
    first = soil.remove(box, "primary")
    assert first > 0
    assert soil.remove(box, "secondary") == 0.0
    assert soil.excavated_m3_by_tool() == {**dict.fromkeys(TOOL_CODES, 0.0), "primary": first}


def test_per_tool_volumes_add_up() -> None:
    """Primary and secondary volumes sum to the total removed."""
    soil = grid()
    soil.remove(Cuboid((0.0, 0.0, -12 * IN), (30 * IN, 30 * IN, 0.0)), "primary")
    soil.remove(Cuboid((20 * IN, 20 * IN, -20 * IN), (40 * IN, 40 * IN, -5 * IN)), "secondary")
    by_tool = soil.excavated_m3_by_tool()
    assert by_tool["primary"] + by_tool["secondary"] == pytest.approx(soil.excavated_m3)
    assert by_tool["secondary"] > 0


def test_boxes_outside_the_site_remove_nothing() -> None:
    """A box above the surface or beside the site is empty; one straddling the edge is clipped."""
    soil = grid()
    assert soil.remove(Cuboid((0.0, 0.0, 0.0), (1.0, 1.0, 1.0)), "primary") == 0.0
    straddle = Cuboid((-1.0, -1.0, -1 * IN), (1 * IN, 1 * IN, 1.0))
    assert soil.remove(straddle, "primary") == soil.cell_volume_m3


def test_is_free() -> None:
    """A box is free once its soil is removed, even when an object's cells remain in it."""
    soil = grid()
    box = Cuboid((24 * IN, 0.0, -36 * IN), (36 * IN, 12 * IN, -24 * IN))
    assert not soil.is_free(box)
    soil.remove(box, "secondary")
    assert soil.is_free(box)
    assert soil.is_free(Cuboid((0.0, 0.0, 0.0), (1.0, 1.0, 1.0)))


def test_unknown_tool_is_rejected() -> None:
    """Only the two excavating tools remove soil."""
    with pytest.raises(SimulationError, match="tool must be one of"):
        grid().remove(Cuboid((0.0, 0.0, -1.0), (1.0, 1.0, 0.0)), "scanner")


def test_read_only_views() -> None:
    """The viewer's arrays cannot be written."""
    soil = grid()
    with pytest.raises(ValueError):
        soil.removed_by[0, 0, 0] = 1


def _reference_bordering(soil: SoilGrid, box: Cuboid) -> dict[int, tuple[list[int], list[int]]]:
    """Object cells within one cell of `box` with a removed face neighbour, over the whole grid."""
    removed = soil.removed_mask
    near = np.zeros_like(removed)
    near[1:] |= removed[:-1]
    near[:-1] |= removed[1:]
    near[:, 1:] |= removed[:, :-1]
    near[:, :-1] |= removed[:, 1:]
    near[:, :, 1:] |= removed[:, :, :-1]
    near[:, :, :-1] |= removed[:, :, 1:]
    inner = soil.index_box(box, grow_cells=1)
    out: dict[int, tuple[list[int], list[int]]] = {}
    if inner is None:
        return out
    mask = np.zeros_like(removed)
    mask[inner] = True
    border = np.where(near & mask, soil.object_id, 0)
    for object_id in np.unique(border):
        if object_id:
            idx = np.argwhere(border == object_id)
            out[int(object_id)] = (idx.min(axis=0).tolist(), idx.max(axis=0).tolist())
    return out


def test_cell_ranges_serve_every_query_of_a_pass() -> None:
    """Over random boxes, the queries on `index_ranges` equal the box queries and a reference.

    A pass computes its cells once (`index_ranges`) for the objects, the removal and the
    exposure; the bordering cells equal a whole-grid reference, at the site's edges too.
    """
    rng = np.random.default_rng(7)
    by_box, by_cells = grid(), grid()
    bordering = 0
    size = 5 * FT
    for _ in range(120):
        lo = rng.uniform(-0.1 * size, size, 3) - np.array([0.0, 0.0, size])
        hi = lo + rng.uniform(0.0, 0.5 * size, 3)
        box = Cuboid((lo[0], lo[1], lo[2]), (hi[0], hi[1], hi[2]))
        cells = by_cells.index_ranges(box)
        assert (cells is None) == (by_box.index_box(box) is None)
        assert by_cells.objects_in_cells(cells).tolist() == by_box.object_cells_in(box).tolist()
        tool = ("primary", "secondary")[int(rng.integers(2))]
        assert by_cells.remove_cells(cells, tool) == by_box.remove(box, tool)
        ours = {k: (lo_.tolist(), hi_.tolist())
                for k, (lo_, hi_) in by_cells.bordering_cells(cells).items()}
        assert ours == {k: (lo_.tolist(), hi_.tolist())
                        for k, (lo_, hi_) in by_box.bordering_object_cells(box).items()}
        assert ours == _reference_bordering(by_cells, box)
        bordering += bool(ours)
    assert bordering > 10  # the objects were laid bare often enough to test it
    assert np.array_equal(by_box.removed_by, by_cells.removed_by)
    assert by_cells.excavated_m3 > 0


def test_a_pass_far_from_every_object_is_not_near_one() -> None:
    """`any_object_near` is False only where no object is met or bordered, and True beside one."""
    rng = np.random.default_rng(11)
    soil = grid()
    size = 5 * FT
    far = 0
    for _ in range(200):
        lo = rng.uniform(0.0, size, 3) - np.array([0.0, 0.0, size])
        hi = lo + rng.uniform(0.0, 0.3 * size, 3)
        cells = soil.index_ranges(Cuboid((lo[0], lo[1], lo[2]), (hi[0], hi[1], hi[2])))
        soil.remove_cells(cells, "secondary")
        if not soil.any_object_near(cells):
            far += 1
            assert soil.objects_in_cells(cells).size == 0 and soil.bordering_cells(cells) == {}
    assert 0 < far < 200
    # the layer of cells on the obstruction's top face (it spans x 28-32 in, z -32 to -28 in)
    beside = grid().index_ranges(Cuboid((28 * IN, 0.0, -28 * IN), (32 * IN, size, -27 * IN)))
    assert grid().objects_in_cells(beside).size == 0 and grid().any_object_near(beside)


def test_the_ids_present_are_numpy_unique_s() -> None:
    """The ids counted in a box of cells are np.unique's, in order and type."""
    from rex_bt.sim.soil import _ids_present

    rng = np.random.default_rng(0)
    for _ in range(500):
        cells = (rng.integers(0, 7, size=(3, 4, 5)) * rng.integers(0, 2)).astype(np.int16)
        got = _ids_present(cells)
        assert got.tolist() == np.unique(cells).tolist() and got.dtype == np.int16
