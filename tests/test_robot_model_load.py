"""RexArm.load builds a placement's models once per process; every arm it returns is a fresh one."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from test_robot_arm_context import PLACEMENT, _plan

import robot.model
from robot.boxes import Lru
from robot.model import URDF_PATH, RexArm, TruckPlacement


@pytest.fixture(autouse=True)
def empty_cache(monkeypatch: pytest.MonkeyPatch) -> Lru[tuple[bytes, str], object]:
    """Each test starts with no built models (and leaves the process's cache alone)."""
    cache: Lru[tuple[bytes, str], object] = Lru(8)
    monkeypatch.setattr(robot.model, "_BUILT", cache)
    return cache


def _shape(shape: object) -> tuple[str, tuple[float, ...]]:
    sizes = [np.atleast_1d(getattr(shape, a)) for a in ("halfSide", "radius", "halfLength")
             if hasattr(shape, a)]
    return type(shape).__name__, tuple(float(v) for a in sizes for v in a)


def _geometry(arm: RexArm) -> list[tuple[str, int, np.ndarray, tuple[str, tuple[float, ...]]]]:
    return [(g.name, g.parentJoint, g.placement.homogeneous, _shape(g.geometry))
            for g in arm.collision_model.geometryObjects]


def test_a_cached_arm_equals_a_built_one_and_plans_the_same(
    empty_cache: Lru[tuple[bytes, str], object],
) -> None:
    """The second load (from the cache) has the first's model and geometry and plans bit for bit."""
    built = RexArm.load(PLACEMENT)
    cached = RexArm.load(PLACEMENT)
    assert len(empty_cache._items) == 1  # one build for both
    model, cmodel = RexArm._build(URDF_PATH, URDF_PATH.read_bytes(), PLACEMENT)
    assert cached.model == model == built.model
    for (name, joint, placement, shape), (name2, joint2, placement2, shape2) in zip(
            _geometry(cached), _geometry(RexArm(model, cmodel, PLACEMENT)), strict=True):
        assert (name, joint, shape) == (name2, joint2, shape2)
        assert np.array_equal(placement, placement2)
    a, b = _plan(cached), _plan(RexArm(model, cmodel, PLACEMENT))
    assert np.array_equal(a.q_end, b.q_end)
    assert (a.duration_s, a.samples, a.min_clearance_m) == (b.duration_s, b.samples,
                                                              b.min_clearance_m)


def test_each_load_is_an_arm_of_its_own() -> None:
    """Changing one arm's model, data or context leaves the next load untouched."""
    first = RexArm.load(PLACEMENT)
    _plan(first)
    first.model.lowerPositionLimit[0] = -99.0
    first.collision_model.geometryObjects[0].placement = pin.SE3.Identity()
    second = RexArm.load(PLACEMENT)
    assert second.model is not first.model and second.data is not first.data
    assert second.model.lowerPositionLimit[0] != -99.0
    assert second.collision_model.geometryObjects[0].placement != pin.SE3.Identity()
    assert not second.context._made


def test_the_cache_is_keyed_by_the_urdf_text_and_the_placement(
    tmp_path: Path, empty_cache: Lru[tuple[bytes, str], object],
) -> None:
    """Another placement, -0.0 for 0.0, or an edited URDF is built anew; a copied one is not."""
    here = RexArm.load(TruckPlacement(-2.5, 1.5, 0.0))
    there = RexArm.load(TruckPlacement(-2.5, 1.0, 0.0))
    assert not np.array_equal(here.model.jointPlacements[1].translation,
                              there.model.jointPlacements[1].translation)
    RexArm.load(TruckPlacement(-2.5, 1.5, -0.0))
    assert len(empty_cache._items) == 3
    urdf = tmp_path / "arm.urdf"
    urdf.write_text(URDF_PATH.read_text(encoding="utf-8"), encoding="utf-8")
    copy = RexArm.load(PLACEMENT, urdf_path=urdf)
    assert copy.model == here.model and len(empty_cache._items) == 3  # the same text: no build
    text = URDF_PATH.read_text(encoding="utf-8")
    joint = text.index('name="boom_lift"')
    limit = text.index('velocity="', joint) + len('velocity="')
    urdf.write_text(text[:limit] + "0.123" + text[text.index('"', limit):], encoding="utf-8")
    edited = RexArm.load(PLACEMENT, urdf_path=urdf)
    assert edited.v_max[1] == 0.123 and here.v_max[1] != 0.123
