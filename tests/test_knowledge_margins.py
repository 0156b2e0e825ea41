"""The knowledge's own margins and rule boundaries, with no strategy clipping in between."""

from __future__ import annotations

import pytest
from knowledge_fixtures import dry_run

from rex_bt.knowledge.decisions import Decision
from rex_bt.knowledge.planning import Planner, ToolSizes
from rex_bt.knowledge.rulebook import load_rulebook
from rex_bt.record.tally import Tally
from rex_bt.world.geometry import Cuboid
from rex_bt.world.units import IN_M
from rex_bt.world_model.model import WorldModel
from rex_bt.world_model.objects import KnownObject

SITE = Cuboid((0.0, 0.0, -60 * IN_M), (60 * IN_M, 60 * IN_M, 0.0))
SIZES = ToolSizes((0.3, 0.3, 0.3), (0.15, 0.15, 0.15), 6 * IN_M)


@pytest.mark.parametrize("world", ["paper_example.yaml", "target_along_y.yaml", "rex_field.yaml"])
def test_modern_18in_primary_domains_keep_the_zone_from_every_believed_object(world: str) -> None:
    """Under modern_18in every primary domain the knowledge plans is >= 18 in from what it knows."""
    rules = load_rulebook("modern_18in")
    zone_m = rules.tolerance_zone.width_m
    assert zone_m == pytest.approx(18 * IN_M)
    gaps: list[tuple[str, str, float]] = []

    def check(decision: Decision, model: WorldModel) -> None:
        if decision.activity != "primary":
            return
        assert decision.domain is not None
        for obj in model.objects.values():
            gaps.append((decision.region, obj.name, decision.domain.distance_to(obj.envelope)))

    steps, outcome, _, site = dry_run(world, rules, on_decision=check)
    assert outcome == "exposed"
    assert ("primary", "top slice") in steps and gaps
    too_close = [g for g in gaps if g[2] < zone_m - 1e-9]
    assert not too_close, too_close
    # the believed envelopes hold the truth, so the truth is at least as far
    metrics = site.metrics()
    assert metrics.strikes == 0
    assert metrics.min_primary_clearance_m >= zone_m
    assert metrics.target_exposed_pct == 100.0


def test_planner_clearance_is_the_largest_of_rule_tool_and_zone() -> None:
    """The planner's clearance is the zone when it is widest, the tool's or the rule's otherwise."""
    paper, modern = load_rulebook(), load_rulebook("modern_18in")
    assert Planner(modern, SIZES, Tally()).clearance_m == pytest.approx(18 * IN_M)
    assert Planner(paper, SIZES, Tally()).clearance_m == pytest.approx(6 * IN_M)
    wide_tool = ToolSizes(SIZES.primary, SIZES.secondary, 9 * IN_M)
    assert Planner(paper, wide_tool, Tally()).clearance_m == pytest.approx(9 * IN_M)
    assert Planner(modern, wide_tool, Tally()).clearance_m == pytest.approx(18 * IN_M)


def _model_with_closest_top_at(depth_m: float) -> WorldModel:
    """A site whose only believed object's top face lies `depth_m` below the surface."""
    model = WorldModel(SITE, "target")
    top_z = SITE.hi[2] - depth_m
    bounds = Cuboid((0.0, 34 * IN_M, top_z - 4 * IN_M), (60 * IN_M, 38 * IN_M, top_z))
    model.objects["target"] = KnownObject("target", "target", bounds, 0.0, "suspected", "map")
    return model


def test_top_slice_skipped_when_the_closest_object_is_exactly_18_in_deep() -> None:
    """Rule 3 needs the closest object deeper than 18 in: at exactly 18 in the slice is skipped."""
    rules = load_rulebook()
    planner = Planner(rules, SIZES, Tally())
    assert planner.plan_top_slice(_model_with_closest_top_at(rules.top_slice.min_depth_m)) is None
    (skipped,) = planner.skipped
    assert skipped.region == "top slice" and "18 in <= 18 in" in skipped.reason


def test_top_slice_planned_just_deeper_than_18_in_down_to_6_in_above() -> None:
    """At 19 in the slice covers the whole footprint down to 6 in above the object (13 in deep)."""
    planner = Planner(load_rulebook(), SIZES, Tally())
    decision = planner.plan_top_slice(_model_with_closest_top_at(19 * IN_M))
    assert decision is not None and decision.domain is not None
    dom = decision.domain
    assert dom.lo[:2] == SITE.lo[:2] and dom.hi == SITE.hi
    assert dom.lo[2] == pytest.approx(-13 * IN_M)
    assert planner.plan_top_slice(_model_with_closest_top_at(19 * IN_M)) is None  # decided once


def test_top_slice_under_the_zone_stops_the_zone_above_the_object() -> None:
    """With an 18 in zone wider than rule 3's 6 in, a 30 in deep object leaves a 12 in slice."""
    planner = Planner(load_rulebook("modern_18in"), SIZES, Tally())
    decision = planner.plan_top_slice(_model_with_closest_top_at(30 * IN_M))
    assert decision is not None and decision.domain is not None
    assert decision.domain.lo[2] == pytest.approx(-12 * IN_M)


def test_top_slice_never_deeper_than_the_rulebook_maximum() -> None:
    """An object 50 in deep would allow a 44 in slice; the rulebook caps it at 36 in."""
    planner = Planner(load_rulebook(), SIZES, Tally())
    decision = planner.plan_top_slice(_model_with_closest_top_at(50 * IN_M))
    assert decision is not None and decision.domain is not None
    assert decision.domain.lo[2] == pytest.approx(-36 * IN_M)
