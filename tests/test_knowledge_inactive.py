"""Regions the rules set inactive are kept with their rule; corners and trenches keep bands."""

from __future__ import annotations

import pytest

from rex_bt.knowledge.decisions import Decision
from rex_bt.knowledge.planning import Planner, ToolSizes
from rex_bt.knowledge.rulebook import load_rulebook
from rex_bt.record.tally import Tally
from rex_bt.world.geometry import Cuboid
from rex_bt.world.units import IN_M
from rex_bt.world_model.model import WorldModel
from rex_bt.world_model.objects import Domain, KnownObject

SITE = Cuboid((0.0, 0.0, -60 * IN_M), (60 * IN_M, 60 * IN_M, 0.0))
# The target 4 in square along x, 28 to 32 in across, its top 26 in down.
TARGET = Cuboid((0.0, 28 * IN_M, -30 * IN_M), (60 * IN_M, 32 * IN_M, -26 * IN_M))
SIZES = ToolSizes((0.3, 0.3, 0.3), (0.15, 0.15, 0.15), 6 * IN_M)
# A primary element wider (0.6 m) than either band beside the target (20 in = 0.508 m).
WIDE = ToolSizes((0.3, 0.6, 0.3), (0.15, 0.15, 0.15), 6 * IN_M)


def _model(*obstructions: Cuboid) -> WorldModel:
    """The site with its target identified and these obstructions known exactly."""
    model = WorldModel(SITE, "target")
    model.objects["target"] = KnownObject("target", "target", TARGET, 0.0, "confirmed", "radar")
    for k, box in enumerate(obstructions, start=1):
        name = f"pipe_{k}"
        model.objects[name] = KnownObject(name, "obstruction", box, 0.0, "confirmed", "radar")
    model.target_identified = True
    return model


def _work(model: WorldModel, decision: Decision) -> None:
    """Record `decision`'s domain as excavated."""
    assert decision.domain is not None
    model.activate(Domain(decision.region, decision.activity, decision.domain, decision.heading,
                          "active", decision.rule))
    model.complete_operating()


def test_corners_too_narrow_for_the_tool_are_recorded_as_inactive_primary_regions() -> None:
    """With no band wide enough, both corners are skipped as primary regions under rule 4."""
    planner = Planner(load_rulebook(), WIDE, Tally())
    model = _model()
    top = planner.next_primary(model)
    assert top is not None and top.region == "top slice"
    assert planner.next_primary(model) is None
    assert [(d.activity, d.region, d.rule, d.domain) for d in planner.skipped] == [
        ("primary", "origin corner", "prim_ex_plan::corner", None),
        ("primary", "far corner along x", "prim_ex_plan::corner", None),
    ]


def test_a_skipped_top_slice_is_an_inactive_primary_region_under_rule_3() -> None:
    """A target within 18 in of the surface skips the top slice, recorded as primary, rule 3."""
    planner = Planner(load_rulebook(), SIZES, Tally())
    model = _model(Cuboid((0.0, 10 * IN_M, -20 * IN_M), (60 * IN_M, 14 * IN_M, -16 * IN_M)))
    assert planner.plan_top_slice(model) is None
    (skipped,) = planner.skipped
    assert (skipped.activity, skipped.region, skipped.rule) == (
        "primary", "top slice", "prim_ex_plan::top_slice")


def test_the_trench_spans_the_target_and_beyond_target_past_both_faces() -> None:
    """Where no domain reached the target, the trench runs its length, 2 in past each side face."""
    rules = load_rulebook("improved")
    planner = Planner(rules, WIDE, Tally())
    model = _model()
    while planner.next_primary(model) is not None:
        pass
    trench = planner.next_secondary(model)
    assert trench is not None and trench.region == "trench 1" and trench.domain is not None
    beyond = rules.secondary.beyond_target_m
    assert beyond == pytest.approx(2 * IN_M)
    assert trench.domain.lo[1] == pytest.approx(TARGET.lo[1] - beyond)
    assert trench.domain.hi[1] == pytest.approx(TARGET.hi[1] + beyond)
    assert (trench.domain.lo[0], trench.domain.hi[0]) == pytest.approx((SITE.lo[0], SITE.hi[0]))


def test_corners_keep_the_wall_margin_and_a_middle_under_an_obstruction_is_skipped() -> None:
    """The origin corner's band starts 2 in off the wall; a middle with no soil left is skipped.

    A pipe across the site just under the surface at x = 30 in stops both corners short of it;
    between them its 6 in middle clearance reaches above the floor, so the middle is skipped.
    """
    rules = load_rulebook()
    planner = Planner(rules, SIZES, Tally())
    crossing = Cuboid((28 * IN_M, 0.0, -6 * IN_M), (32 * IN_M, 60 * IN_M, -2 * IN_M))
    model = _model(crossing)
    corners = []
    for _ in range(2):
        decision = planner.next_primary(model)
        assert decision is not None and "corner" in decision.region and decision.domain
        corners.append(decision)
        _work(model, decision)
    band = (corners[0].domain.lo[1], corners[0].domain.hi[1])  # type: ignore[union-attr]
    assert band == pytest.approx((SITE.lo[1] + rules.corners.wall_margin_m,
                                  TARGET.lo[1] - planner.clearance_m))
    assert planner.next_primary(model) is None
    middle = [d for d in planner.skipped if d.region == "middle"]
    assert [(d.activity, d.rule) for d in middle] == [("primary", "prim_ex_plan::middle")]
