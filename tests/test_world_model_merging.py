"""How detections are matched to what the world model knows, and which estimate wins."""

from __future__ import annotations

import pytest

from rex_bt.interface import Detection
from rex_bt.world.geometry import Cuboid
from rex_bt.world_model.model import WorldModel
from rex_bt.world_model.objects import KnownObject

SITE = Cuboid((0.0, 0.0, -1.524), (1.524, 1.524, 0.0))
PIPE_LEFT = Cuboid((0.0, 0.70, -0.80), (0.70, 0.80, -0.70))  # a pipe seen over x 0..0.7 m


def _model_with(*objects: KnownObject) -> WorldModel:
    model = WorldModel(SITE, "target")
    for obj in objects:
        model.objects[obj.name] = obj
    return model


def _sensed(name: str, bounds: Cuboid, unc: float = 0.01, source: str = "radar",
            ferrous: bool | None = None) -> KnownObject:
    return KnownObject(name, "obstruction", bounds, unc, "detected", source, ferrous)


def test_a_new_object_keeps_its_sensor_and_ferrous_reading() -> None:
    """An unexpected detection is added with the sensor that saw it and its ferrous reading."""
    model = _model_with()
    model.integrate([Detection(PIPE_LEFT, 0.02, "magnetometer", ferrous=True)])
    found = model.objects["found_1"]
    assert (found.source, found.ferrous, found.uncertainty_m) == ("magnetometer", True, 0.02)
    assert found.status == "detected" and found.bounds == PIPE_LEFT


def test_a_short_view_further_along_a_pipe_is_that_pipe() -> None:
    """A 0.25 m stretch on a known pipe's line, apart from it, extends the pipe (no new object)."""
    model = _model_with(_sensed("pipe", PIPE_LEFT))
    stretch = Cuboid((1.00, 0.70, -0.80), (1.25, 0.80, -0.70))
    model.integrate([Detection(stretch, 0.01, "radar")])
    assert sorted(model.objects) == ["pipe"]
    pipe = model.objects["pipe"]
    assert pipe.bounds.lo[0] == 0.0 and pipe.bounds.hi[0] == 1.25


def test_a_short_box_beside_a_pipe_line_is_a_new_object() -> None:
    """A box off the pipe's cross-section is not on its line: it is a new object."""
    model = _model_with(_sensed("pipe", PIPE_LEFT))
    beside = Cuboid((1.00, 1.00, -0.80), (1.25, 1.10, -0.70))
    model.integrate([Detection(beside, 0.01, "radar")])
    assert sorted(model.objects) == ["found_1", "pipe"]


def test_a_detection_goes_to_the_object_it_overlaps_most() -> None:
    """One detection touching two known envelopes updates the one it shares most volume with."""
    a = _sensed("a", Cuboid((0.0, 0.0, -1.0), (0.5, 0.5, -0.5)), unc=0.05)
    b = _sensed("b", Cuboid((0.5, 0.0, -1.0), (1.0, 0.5, -0.5)), unc=0.05)
    model = _model_with(a, b)
    seen = Cuboid((0.05, 0.0, -1.0), (0.52, 0.5, -0.5))  # mostly over a, 2 cm into b
    model.integrate([Detection(seen, 0.01, "sonar")])
    assert model.objects["a"].source == "sonar"
    assert model.objects["b"] == b


def test_two_detections_in_one_report_never_update_one_object() -> None:
    """A report's detections are of distinct objects: the second one is a new object."""
    model = _model_with(_sensed("pipe", PIPE_LEFT, unc=0.05))
    near = Cuboid((0.0, 0.71, -0.79), (0.70, 0.79, -0.71))
    also = Cuboid((0.1, 0.72, -0.78), (0.3, 0.78, -0.72))
    model.integrate([Detection(near, 0.01, "radar"), Detection(also, 0.01, "sonar")])
    assert sorted(model.objects) == ["found_1", "pipe"]


def test_a_vaguer_reading_keeps_the_better_uncertainty_and_ferrous() -> None:
    """A less precise sensor never widens the uncertainty; an unknown ferrous keeps the known."""
    model = _model_with(_sensed("pipe", PIPE_LEFT, unc=0.01, ferrous=True))
    model.integrate([Detection(PIPE_LEFT, 0.05, "sonar", ferrous=None)])
    pipe = model.objects["pipe"]
    assert pipe.uncertainty_m == 0.01 and pipe.ferrous is True
    model.integrate([Detection(PIPE_LEFT, 0.005, "radar", ferrous=False)])
    assert model.objects["pipe"].uncertainty_m == 0.005
    assert model.objects["pipe"].ferrous is False


def test_extending_an_object_records_the_new_bounds() -> None:
    """An extension through a site face replaces the bounds and reports `object_extended`."""
    model = _model_with(_sensed("pipe", PIPE_LEFT))
    longer = Cuboid((-10.0, 0.70, -0.80), (0.70, 0.80, -0.70))
    change = model.extend("pipe", longer)
    assert model.objects["pipe"].bounds == longer
    assert (change.change, change.name) == ("object_extended", "pipe")
    assert change.detail["bounds"] == longer.as_dict()


def test_a_summary_rounds_the_uncertainty_to_10_micrometres() -> None:
    """Events carry the uncertainty to five decimals of a metre."""
    obj = _sensed("pipe", PIPE_LEFT, unc=0.0123456)
    summary = obj.summary()
    assert summary["uncertainty_m"] == pytest.approx(0.01235, abs=1e-12)
    assert summary["name"] == "pipe" and summary["status"] == "detected"
