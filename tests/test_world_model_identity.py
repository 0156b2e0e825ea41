"""The world model and close views (issue 28): a mismatch doubts the target, a match confirms it.

The preplan is decoy_at_drawn_line's: a 6 in steel gas main drawn at y = 1 ft 6 in, 3 ft 6 in
down, claiming 3 in; the 2 in steel service truly lies there and the main 2 ft further on.
"""

from __future__ import annotations

from pathlib import Path

from rex_bt.interface import Detection, Observation
from rex_bt.world.geometry import Cuboid
from rex_bt.world.scenario import load_scenario
from rex_bt.world_model.model import WorldModel
from rex_bt.world_model.preplan import from_preplan

WORLDS = Path(__file__).resolve().parent.parent / "worlds"
FT, IN = 0.3048, 0.0254
SIGMA_M, CONFUSION = 0.00635, 0.1  # a realistic close view's figures


def _model() -> WorldModel:
    """The preplan as keyhole makes it: a scan or a close view may find the target 4 ft off."""
    spec = load_scenario(WORLDS / "decoy_at_drawn_line.yaml").spec
    return from_preplan(spec, map_search_m=48 * IN, min_confidence=0.9,
                                   search_reach_m=48 * IN)


def _pipe(y_ft: float, depth_ft: float, side_in: float, x_in: tuple[float, float]) -> Cuboid:
    h = side_in * IN / 2
    y, z = y_ft * FT, -depth_ft * FT
    return Cuboid((x_in[0] * IN, y - h, z - h), (x_in[1] * IN, y + h, z + h))


def _uncovered(box: Cuboid, side_in: float, material: str = "steel") -> Detection:
    """What an air-knife pass reports: the bare part's box and the close view of it."""
    seen = Observation((side_in * IN, side_in * IN), material, 0, ((box.lo[0], box.hi[0]),),
                       SIGMA_M, CONFUSION)
    return Detection(box, 0.5 * IN, "exposure", observed=seen)


def _believe_at(model: WorldModel, box: Cuboid, uncertainty_m: float = 0.03) -> None:
    """A radar scan reports a pipe at `box`: the model takes it for the target."""
    model.integrate([Detection(box, uncertainty_m, "radar", True, model.site)])
    assert model.target_identified and model.target is not None


def test_the_preplan_keeps_the_work_orders_record() -> None:
    """The preplan's target record: 6 in steel along x, carries gas; the map's drawn place kept."""
    model = _model()
    assert model.record is not None and model.drawn is not None
    assert (model.record.describe(), model.record.axis, model.record.carries_gas) == (
        "6 in steel", 0, True)
    assert model.mapped == frozenset({"gas_main"})
    assert model.target_epoch == 0 and model.rejected == ()


def test_a_mismatching_view_where_the_target_was_believed_doubts_it() -> None:
    """A 2 in service uncovered where the 6 in main was believed: doubt, epoch +1, rejected."""
    model = _model()
    drawn = model.drawn
    assert drawn is not None
    _believe_at(model, _pipe(1.5, 3.25, 2, (0, 60)))  # the scan saw the service
    changes = model.integrate([_uncovered(_pipe(1.5, 3.25, 2, (0, 12)), 2)], exposed=True)
    assert model.target_identified is False
    assert model.target_epoch == 1
    assert [r.name for r in model.rejected] != []
    rejected = model.rejected[0]
    assert rejected.confidence < 0.01 and rejected.name in model.objects
    assert model.objects[rejected.name].role == "obstruction"
    target = model.objects["gas_main"]
    assert target.status == "suspected" and target.seen is None
    assert target.bounds == drawn.bounds  # back where the map drew it
    assert target.uncertainty_m >= drawn.uncertainty_m
    assert any(c.change == "target_doubted" for c in changes)


def test_a_mismatch_inside_the_believed_envelope_doubts_the_target() -> None:
    """A scan's box beside the service, its uncertainty reaching over it: the mismatch doubts.

    The supervisor believes the target anywhere in its envelope (the bounds grown by their
    uncertainty); a sensor's box narrower than the object (a Student-t reading) still says
    the target may be where the service was uncovered.
    """
    model = _model()
    beside = Cuboid((0.0, 0.413, -1.067), (5 * FT, 0.413, -0.925))  # a degenerate reading
    _believe_at(model, beside, uncertainty_m=0.16)
    assert model.target is not None
    service = _pipe(1.5, 3.25, 2, (0, 12))
    assert service.overlaps(model.target.envelope)
    model.integrate([_uncovered(service, 2)], exposed=True)
    assert model.target_epoch == 1, "the service inside the believed envelope did not doubt it"
    assert model.target_identified is False


def test_a_matching_view_confirms_the_target() -> None:
    """The 6 in main uncovered where it was believed: seen, confident, identified, no doubt."""
    model = _model()
    main_ = _pipe(3.5, 3.5, 6, (0, 60))
    _believe_at(model, main_)
    model.integrate([_uncovered(_pipe(3.5, 3.5, 6, (0, 24)), 6)], exposed=True)
    target = model.objects["gas_main"]
    assert target.seen is not None and model.seen_as_target(target.seen)
    assert model.target_confidence > 0.99
    assert model.target_identified is True
    assert model.target_epoch == 0 and model.rejected == ()
    assert target.seen.bare_m == ((0.0, 24 * IN),)


def test_bare_spans_of_two_views_of_the_target_join() -> None:
    """Two uncovered stretches of the target, in two reports: its view holds both spans."""
    model = _model()
    _believe_at(model, _pipe(3.5, 3.5, 6, (0, 60)))
    model.integrate([_uncovered(_pipe(3.5, 3.5, 6, (0, 24)), 6)], exposed=True)
    model.integrate([_uncovered(_pipe(3.5, 3.5, 6, (24, 48)), 6)], exposed=True)
    target = model.objects["gas_main"]
    assert target.seen is not None
    assert target.seen.bare_m == ((0.0, 48 * IN),)


def test_a_matching_view_found_off_the_believed_place_becomes_the_target() -> None:
    """A trial slit uncovers a 6 in steel line 2 ft off the drawn place: it is the target.

    Nothing else matches the record; leaving the find an obstruction while the target stays
    `suspected` where the map drew it is what ends the potholing `not_found`.
    """
    model = _model()
    slit = _pipe(3.5, 3.5, 6, (28, 32))  # a 4 in slit across the line, 2 ft from the drawing
    model.integrate([_uncovered(slit, 6)], exposed=True)
    target = model.objects["gas_main"]
    assert target.seen is not None, (
        f"the matching find is {[n for n, o in model.objects.items() if o.seen is not None]}, "
        "not the target")
    assert target.bounds.overlaps(slit)
    assert model.target_identified is True


def test_a_plastic_view_is_never_the_steel_target() -> None:
    """A 6 in plastic line uncovered at the believed place: rejected as the wrong class."""
    model = _model()
    _believe_at(model, _pipe(3.5, 3.5, 6, (0, 60)))
    model.integrate([_uncovered(_pipe(3.5, 3.5, 6, (0, 12)), 6, "plastic")], exposed=True)
    assert model.objects["gas_main"].seen is None
    assert [r.confidence for r in model.rejected] == [0.0]
    assert "plastic" in model.rejected[0].why
