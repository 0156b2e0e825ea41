"""The world model holds what the supervisor believes, never more than it was told."""

from __future__ import annotations

import pytest

from rex_bt.interface import Detection
from rex_bt.world.geometry import Cuboid
from rex_bt.world_model.model import WorldModel
from rex_bt.world_model.objects import Domain, KnownObject

SITE = Cuboid((0.0, 0.0, -1.524), (1.524, 1.524, 0.0))
MAP_TARGET = Cuboid((0.0, 0.85, -1.27), (1.524, 0.95, -1.17))


def _model() -> WorldModel:
    model = WorldModel(SITE, "gas_main")
    model.objects["gas_main"] = KnownObject("gas_main", "target", MAP_TARGET, 0.076,
                                            "suspected", "map")
    return model


def test_a_detection_of_the_mapped_target_identifies_it() -> None:
    """A sensor report inside the map envelope confirms the target and replaces the map's bounds."""
    model = _model()
    seen = Cuboid((0.0, 0.86, -1.26), (1.524, 0.96, -1.16))
    changes = model.integrate([Detection(seen, 0.03, "radar")])
    assert [c.change for c in changes] == ["object_updated", "target_identified"]
    target = model.target
    assert target is not None and target.bounds == seen and target.uncertainty_m == 0.03
    assert target.status == "detected"


def test_an_unexpected_detection_becomes_a_new_obstruction() -> None:
    """Something not on the map is added as found_1, an obstruction."""
    model = _model()
    pipe = Cuboid((0.7, 0.0, -0.8), (0.8, 1.524, -0.7))
    changes = model.integrate([Detection(pipe, 0.03, "magnetometer", ferrous=True)])
    assert [(c.change, c.name) for c in changes] == [("object_added", "found_1")]
    assert model.objects["found_1"].role == "obstruction"
    assert model.target is None


def test_views_of_one_pipe_add_up_along_its_length() -> None:
    """Two exposures of different stretches of the target merge into one longer object."""
    model = _model()
    model.integrate([Detection(Cuboid((0.0, 0.86, -1.26), (1.524, 0.96, -1.16)), 0.03, "radar")])
    left = Cuboid((0.0, 0.861, -1.259), (0.5, 0.959, -1.161))
    right = Cuboid((1.0, 0.861, -1.259), (1.524, 0.959, -1.161))
    model.integrate([Detection(left, 0.0127, "exposure")], exposed=True)
    model.integrate([Detection(right, 0.0127, "exposure")], exposed=True)
    target = model.objects["gas_main"]
    assert target.status == "exposed"
    assert target.bounds.lo[0] == pytest.approx(0.0) and target.bounds.hi[0] == pytest.approx(1.524)
    assert target.uncertainty_m == pytest.approx(0.0127)
    assert len(model.objects) == 1


def test_a_completed_operating_domain_becomes_a_working_domain() -> None:
    """Completing the operating domain moves it to the working domains (paper 2.2)."""
    model = _model()
    region = Cuboid((0.0, 0.0, -0.5), (1.524, 1.524, 0.0))
    model.activate(Domain("top slice", "primary", region, "down", "inactive", "r"))
    assert model.operating is not None and model.operating.status == "active"
    change = model.complete_operating()
    assert change is not None and change.change == "domain_completed"
    assert model.operating is None
    assert model.working_regions() == [region]
    assert model.floor_z_m() == pytest.approx(-0.5)


def test_two_uncertain_neighbours_in_one_report_stay_two_objects() -> None:
    """A pipe 11 in from the target is a new obstruction, not a second view of the target."""
    model = _model()
    target_seen = Cuboid((0.0, 0.927, -1.10), (1.524, 1.06, -1.07))
    neighbour = Cuboid((0.0, 0.635, -1.22), (1.524, 0.737, -1.12))
    changes = model.integrate([Detection(target_seen, 0.105, "radar"),
                               Detection(neighbour, 0.11, "radar")])
    assert ("object_added", "found_1") in [(c.change, c.name) for c in changes]
    assert model.objects["found_1"].bounds == neighbour
    assert model.objects["gas_main"].bounds == target_seen


def test_the_next_stretch_of_a_pipe_is_the_same_pipe() -> None:
    """An exposure further along a known pipe's line extends it; it is not a new object."""
    model = _model()
    model.integrate([Detection(Cuboid((0.0, 0.86, -1.26), (0.7, 0.96, -1.16)), 0.0127,
                               "exposure")], exposed=True)
    far = Cuboid((0.76, 0.86, -1.26), (1.524, 0.96, -1.16))
    changes = model.integrate([Detection(far, 0.0127, "exposure")], exposed=True)
    assert [c.name for c in changes] == ["gas_main"]
    assert model.objects["gas_main"].bounds.hi[0] == pytest.approx(1.524)
    assert len(model.objects) == 1


def test_a_lone_neighbour_is_not_taken_for_the_mapped_pipe() -> None:
    """A tile that sees only a pipe 9 in beside the mapped target reports a new object."""
    model = _model()
    neighbour = Cuboid((0.0, 0.55, -1.19), (0.76, 0.73, -1.12))
    changes = model.integrate([Detection(neighbour, 0.109, "radar")])
    assert [(c.change, c.name) for c in changes] == [("object_added", "found_1")]
    assert model.objects["gas_main"].status == "suspected"


def test_a_close_up_of_a_pipe_keeps_its_axis() -> None:
    """A short exposure of a long pipe refines its cross-section and keeps its length."""
    model = _model()
    model.integrate([Detection(Cuboid((0.0, 0.86, -1.26), (1.524, 0.96, -1.16)), 0.03, "radar")])
    close_up = Cuboid((0.40, 0.861, -1.259), (0.50, 0.959, -1.161))
    model.integrate([Detection(close_up, 0.0127, "exposure")], exposed=True)
    target = model.objects["gas_main"]
    assert target.bounds.lo[0] == pytest.approx(0.0) and target.bounds.hi[0] == pytest.approx(1.524)
    assert target.bounds.lo[1] == pytest.approx(0.861)


def test_what_a_failed_plan_dug_stays_free_space_when_an_alternative_takes_the_rest() -> None:
    """The worked commands of a plan that failed part-way are working regions, once each.

    The alternative's domain is only the undone rest, so when it completes it leaves them out;
    without `keep_worked` the tools would take the dug half for soil (found on an unseen site:
    the scanner refused the floor of a top slice the auger had half dug).
    """
    model = _model()
    top = Cuboid((0.0, 0.0, -0.14), (1.524, 1.524, 0.0))
    model.activate(Domain("top slice", "primary", top, "down", "active", "prim_ex_plan::top"))
    dug = Cuboid((0.0, 0.0, -0.14), (1.524, 0.9, 0.0))
    changes = model.keep_worked("top slice", [dug])
    assert [(c.change, c.name) for c in changes] == [("worked_kept", "top slice")]
    assert model.keep_worked("top slice", [dug]) == []  # kept once
    rest = Cuboid((0.0, 0.9, -0.14), (1.524, 1.524, 0.0))
    model.activate(Domain("top slice", "secondary", rest, "down", "active",
                          "fallback::primary_to_secondary"))
    model.complete_operating()
    assert model.working_regions() == [rest, dug]
    assert [d.region for d in model.completed()] == [rest]  # no domain completed twice
