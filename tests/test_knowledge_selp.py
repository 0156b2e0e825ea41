"""SELP (paper 4.2.2): obstacles in the path, merged when close, cut the advance into slabs."""

from __future__ import annotations

import pytest

from rex_bt.knowledge.planning import Planner, ToolSizes
from rex_bt.knowledge.rulebook import load_rulebook
from rex_bt.knowledge.selp import BoundingExcavation, plan_secondary
from rex_bt.knowledge.site_frame import TargetFrame
from rex_bt.record.tally import Tally
from rex_bt.world.geometry import Cuboid
from rex_bt.world.units import IN_M
from rex_bt.world_model.model import WorldModel
from rex_bt.world_model.objects import Domain, KnownObject

SITE = Cuboid((0.0, 0.0, -60 * IN_M), (60 * IN_M, 60 * IN_M, 0.0))
# The target runs along x, 34-38 in across; the working domain is the origin side up to 28 in.
TARGET = Cuboid((0.0, 34 * IN_M, -50 * IN_M), (60 * IN_M, 38 * IN_M, -46 * IN_M))
WORKING = Cuboid((0.0, 2 * IN_M, -54 * IN_M), (60 * IN_M, 28 * IN_M, 0.0))
FRAME = TargetFrame.of(SITE, TARGET, 6 * IN_M, 0.3)
SIZES = ToolSizes((0.3, 0.3, 0.3), (0.15, 0.15, 0.15), 6 * IN_M)
BOTTOM_Z_M = -58 * IN_M  # the corners' bottom, 4 in below the working domain


def _pipe(y_lo_in: float, y_hi_in: float) -> Cuboid:
    """A 1 in deep pipe along x across the path, between the working face and the target."""
    return Cuboid((0.0, y_lo_in * IN_M, -30 * IN_M), (60 * IN_M, y_hi_in * IN_M, -29 * IN_M))


def _selp(obstacles: dict[str, Cuboid], merge_m: float) -> list[BoundingExcavation]:
    beyond_m = load_rulebook().secondary.beyond_target_m
    return plan_secondary(
        FRAME, WORKING, 0.0, BOTTOM_Z_M, beyond_m, merge_m, obstacles, Tally()
    )


def _advance(boxes: list[BoundingExcavation]) -> list[BoundingExcavation]:
    return [b for b in boxes if b.kind == "toward_target"]


def test_two_obstacles_2_in_apart_are_one_object_in_the_path() -> None:
    """Pipes 2 in apart (< the rule's 4 in) are one object: one slab past both, then the target."""
    merge_m = load_rulebook().secondary.merge_distance_m
    assert merge_m == pytest.approx(4 * IN_M)
    boxes = _advance(_selp({"a": _pipe(29, 30), "b": _pipe(32, 33)}, merge_m))
    assert [b.obstacles for b in boxes] == [("a", "b"), ()]
    assert [b.heading for b in boxes] == ["+y", "+y"]
    # the first slab ends at the pair's far face, the last 2 in beyond the target's far face
    assert boxes[0].region.lo[1] == pytest.approx(28 * IN_M)
    assert boxes[0].region.hi[1] == pytest.approx(33 * IN_M)
    assert boxes[1].region.lo[1] == pytest.approx(33 * IN_M)
    assert boxes[1].region.hi[1] == pytest.approx(40 * IN_M)


def test_two_obstacles_5_in_apart_stay_two_objects() -> None:
    """Pipes 5 in apart are two objects: one slab to the far face of each, then the target."""
    merge_m = load_rulebook().secondary.merge_distance_m
    boxes = _advance(_selp({"a": _pipe(29, 30), "b": _pipe(35, 36)}, merge_m))
    assert [b.obstacles for b in boxes] == [("a",), ("b",), ()]
    assert [round(b.region.hi[1] / IN_M, 6) for b in boxes] == [30, 36, 40]


def test_obstacles_exactly_the_merge_distance_apart_are_not_merged() -> None:
    """'Closer than' the merge distance merges; a gap of exactly that distance does not."""
    site = Cuboid((0.0, 0.0, -2.0), (2.0, 2.0, 0.0))
    target = Cuboid((0.0, 1.5, -1.5), (2.0, 1.625, -1.375))
    working = Cuboid((0.0, 0.0, -1.75), (2.0, 0.5, 0.0))
    frame = TargetFrame.of(site, target, 0.25, 0.25)

    def slabs(gap_m: float) -> int:
        a = Cuboid((0.0, 0.75, -1.0), (2.0, 0.875, -0.875))
        b = Cuboid((0.0, 0.875 + gap_m, -1.0), (2.0, 1.0 + gap_m, -0.875))
        boxes = plan_secondary(frame, working, 0.0, -1.75, 0.125, 0.125, {"a": a, "b": b}, Tally())
        return len(_advance(boxes))

    assert slabs(0.125) == 3  # exactly 0.125 m apart: two objects
    assert slabs(0.0625) == 2  # closer: one


def test_beneath_the_working_domain_comes_first() -> None:
    """SELP's first excavation is beneath the working domain, down to the corners' bottom."""
    boxes = _selp({}, load_rulebook().secondary.merge_distance_m)
    assert boxes[0].kind == "beneath" and boxes[0].heading == "down"
    assert boxes[0].region.hi[2] == pytest.approx(WORKING.lo[2])
    assert boxes[0].region.lo[2] == pytest.approx(BOTTOM_Z_M)
    assert boxes[0].region.lo[1] == pytest.approx(WORKING.lo[1])
    assert boxes[0].region.hi[1] == pytest.approx(WORKING.hi[1])
    assert [b.kind for b in boxes[1:]] == ["toward_target"]


def _model_after(region: Cuboid, *obstacles: tuple[str, Cuboid]) -> WorldModel:
    """A world model with the target detected and `region` completed as the origin corner."""
    model = WorldModel(SITE, "target")
    model.objects["target"] = KnownObject("target", "target", TARGET, 0.0, "detected", "radar")
    for name, box in obstacles:
        model.objects[name] = KnownObject(name, "obstruction", box, 0.0, "detected", "radar")
    model.target_identified = True
    model.domains.append(
        Domain("origin corner", "primary", region, "down", "completed", "prim_ex_plan::corner")
    )
    return model


def test_the_planner_explains_each_selp_box_from_its_working_domain() -> None:
    """A shallow corner gets SELP boxes beneath it, then toward the target, each explained."""
    shallow = Cuboid((0.0, 2 * IN_M, -30 * IN_M), (60 * IN_M, 28 * IN_M, 0.0))
    planner = Planner(load_rulebook(), SIZES, Tally())
    model = _model_after(shallow)
    first, second = planner.next_secondary(model), planner.next_secondary(model)
    assert first is not None and second is not None
    assert first.region == "origin corner / SELP box 1" and first.rule == "sec_ex_plan::selp"
    assert first.reason == "excavate beneath the working domain, from the origin corner"
    assert first.working_domain == "origin corner" and first.heading == "down"
    assert second.reason == (
        "from the origin corner, advance its face toward and beyond the target's far face"
    )
    assert second.heading == "+y"
    assert planner.next_secondary(model) is None  # paper1985 has no trench rule


def test_the_planner_names_the_obstacles_a_selp_box_goes_under() -> None:
    """An obstacle in the path is named in the reasons of the boxes that meet it."""
    shallow = Cuboid((0.0, 2 * IN_M, -30 * IN_M), (60 * IN_M, 28 * IN_M, 0.0))
    planner = Planner(load_rulebook(), SIZES, Tally())
    cable = Cuboid((0.0, 20 * IN_M, -40 * IN_M), (60 * IN_M, 30 * IN_M, -39 * IN_M))
    model = _model_after(shallow, ("cable", cable))  # under the corner and into the path
    first, second = planner.next_secondary(model), planner.next_secondary(model)
    assert first is not None and second is not None
    assert first.reason == "excavate around and beneath cable, from the origin corner"
    assert "advance its face under cable toward" in second.reason
