"""The world model trusts a scan over a map that is off, and keeps the mapped place possible."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from rex_bt.interface import Detection
from rex_bt.world.geometry import Cuboid
from rex_bt.world.scenario import load_scenario
from rex_bt.world_model.matching import displaced_from_map
from rex_bt.world_model.model import WorldModel
from rex_bt.world_model.objects import AS_MAPPED
from rex_bt.world_model.preplan import from_preplan

WORLDS = Path(__file__).resolve().parent.parent / "worlds"
FT, IN = 0.3048, 0.0254


def _model(search_m: float) -> WorldModel:
    """The map-off world's preplan: the target drawn 1 ft off its line, claiming 3 in."""
    return from_preplan(load_scenario(WORLDS / "map_off_target.yaml").spec, search_m)


def _true_target() -> Cuboid:
    return load_scenario(WORLDS / "map_off_target.yaml").target.bounds


SITE = Cuboid((0.0, 0.0, -5 * FT), (5 * FT, 5 * FT, 0.0))


def _seen(bounds: Cuboid, ferrous: bool | None = True, scanned: Cuboid | None = SITE) -> Detection:
    """A radar detection from a scan over `scanned`."""
    return Detection(bounds, 0.02, "radar", ferrous=ferrous, scanned=scanned)


def test_a_scan_moves_a_record_the_map_drew_off_and_says_so() -> None:
    """The target found 1 ft from the map is the target where scanned; the map's place stays."""
    model = _model(2 * FT)
    seen = _seen(_true_target())
    changes = model.integrate([seen])
    kinds = [c.change for c in changes]
    assert "map_disagreed" in kinds and "target_identified" in kinds
    assert model.target is not None and model.target.bounds == seen.bounds
    ghost = model.objects["gas_main" + AS_MAPPED]
    assert ghost.role == "obstruction" and ghost.status == "suspected" and ghost.source == "map"
    (disagreed,) = [c for c in changes if c.change == "map_disagreed"]
    assert disagreed.detail["scan_minus_map_m"][1] == round(FT, 4)  # y: +1 ft
    record = _model(2 * FT).objects["gas_main"]
    assert disagreed.detail["map_uncertainty_m"] == round(record.uncertainty_m, 5) > 0.05


def test_without_a_search_radius_the_map_is_taken_at_its_word() -> None:
    """Under a rulebook with no map search (paper1985) the same detection is a new object."""
    model = _model(0.0)
    model.integrate([_seen(_true_target())])
    assert model.target is None and "found_1" in model.objects


def test_a_different_kind_of_thing_is_not_the_record() -> None:
    """No displaced match: wrong ferrousness, a boulder, a short blob, too far, or not looked at."""
    model = _model(2 * FT)
    record = model.objects["gas_main"]
    true = _true_target()
    assert not displaced_from_map(record, _seen(true, ferrous=False), 2 * FT)
    blob = Cuboid(true.lo, (true.lo[0] + 0.3, true.hi[1], true.hi[2]))  # clutter, not a pipe
    assert not displaced_from_map(record, _seen(blob), 2 * FT)
    block = Cuboid(true.lo, (true.lo[0] + 0.4, true.lo[1] + 0.4, true.lo[2] + 0.4))
    assert not displaced_from_map(record, _seen(block), 2 * FT)
    far = Cuboid((true.lo[0], true.lo[1] + 3 * FT, true.lo[2]),
                 (true.hi[0], true.hi[1] + 3 * FT, true.hi[2]))
    assert not displaced_from_map(record, _seen(far), 2 * FT)
    tile = Cuboid((0.0, 2.5 * FT, -5 * FT), (5 * FT, 3.5 * FT, 0.0))  # not over the map's line
    assert not displaced_from_map(record, _seen(true, scanned=tile), 2 * FT)
    assert not displaced_from_map(record, _seen(true, scanned=None), 2 * FT)
    assert displaced_from_map(record, _seen(true), 2 * FT)


def test_map_only_records_are_believed_possible() -> None:
    """A phantom record enters the preplan as a suspected obstruction like any mapped one."""
    model = from_preplan(load_scenario(WORLDS / "phantom_and_plastic.yaml").spec)
    assert model.objects["old_drain"].status == "suspected"
    assert model.objects["old_drain"].role == "obstruction"


def test_a_magnetometer_that_missed_a_steel_pipe_does_not_hide_it() -> None:
    """Unknown ferrousness (no magnetometer reading) may still be a ferrous record, found off."""
    model = _model(2 * FT)
    assert displaced_from_map(model.objects["gas_main"], _seen(_true_target(), ferrous=None),
                              2 * FT)


def test_a_record_drawn_beyond_the_site_edge_is_found_inside_it() -> None:
    """The map may draw a line outside the site; a scan of the whole site looked at its edge."""
    model = _model(4 * FT)
    record = model.objects["gas_main"]
    outside = Cuboid((record.bounds.lo[0], 5.5 * FT, record.bounds.lo[2]),
                     (record.bounds.hi[0], 5.5 * FT + record.bounds.size[1], record.bounds.hi[2]))
    beyond = replace(record, bounds=outside)
    assert not displaced_from_map(beyond, _seen(_true_target()), 4 * FT)
    assert displaced_from_map(beyond, _seen(_true_target()), 4 * FT, SITE)
