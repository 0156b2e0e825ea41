"""Two views of one object: tiles of a sweep join, a closer view keeps its section."""

from __future__ import annotations

from rex_bt.interface import Detection
from rex_bt.world.geometry import Cuboid
from rex_bt.world_model.model import WorldModel
from rex_bt.world_model.objects import KnownObject

SITE = Cuboid((0.0, 0.0, -2.0), (2.0, 2.0, 0.0))
# A pipe along x, 0.25 m square, known from one radar sweep (values exact in binary).
PIPE = Cuboid((0.0, 0.25, -1.0), (1.0, 0.5, -0.75))


def _model(uncertainty_m: float = 0.0625) -> WorldModel:
    """A model holding only the pipe, detected by radar."""
    model = WorldModel(SITE, "target")
    model.objects["pipe"] = KnownObject("pipe", "obstruction", PIPE, uncertainty_m, "detected",
                                        "radar")
    return model


def test_two_tiles_of_one_sweep_join_into_the_box_holding_both() -> None:
    """The same sensor at the same uncertainty: the object becomes the hull of both views."""
    for tile, hull in [  # each side of each axis comes from the view reaching farther there
        (Cuboid((0.5, 0.3125, -1.0625), (1.5, 0.5625, -0.8125)),
         Cuboid((0.0, 0.25, -1.0625), (1.5, 0.5625, -0.75))),
        (Cuboid((-0.5, 0.1875, -0.9375), (0.5, 0.4375, -0.6875)),
         Cuboid((-0.5, 0.1875, -1.0), (1.0, 0.5, -0.6875))),
    ]:
        model = _model()
        model.integrate([Detection(tile, 0.0625, "radar")])
        assert model.objects["pipe"].bounds == hull


def test_a_more_precise_sensor_keeps_its_section_and_only_stretches_the_length() -> None:
    """The same sensor kind but a closer look (smaller uncertainty): its cross-section wins."""
    model = _model(0.125)
    close = Cuboid((0.5, 0.3125, -1.0625), (1.5, 0.5625, -0.8125))
    model.integrate([Detection(close, 0.0625, "radar")])
    obj = model.objects["pipe"]
    assert obj.bounds == Cuboid((0.0, 0.3125, -1.0625), (1.5, 0.5625, -0.8125))
    assert obj.uncertainty_m == 0.0625


def test_a_view_whose_envelope_only_touches_the_pipe_section_is_another_object() -> None:
    """Off the pipe's end, an envelope that just touches its side face is not its next stretch."""
    model = _model(0.0)
    beside = Cuboid((1.25, 0.625, -1.0), (1.75, 0.875, -0.75))  # grown by 0.125: y from 0.5
    changes = model.integrate([Detection(beside, 0.125, "radar")])
    assert [c.change for c in changes] == ["object_added"]
    assert model.objects["pipe"].bounds == PIPE and "found_1" in model.objects
