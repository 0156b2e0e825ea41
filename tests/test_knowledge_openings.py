"""Tests of rex_bt.knowledge.openings: the bench a grazing link needs, and why none may be cut."""

from dataclasses import replace

import pytest

from rex_bt.knowledge.openings import Bench, plan_bench
from rex_bt.knowledge.rulebook import Rulebook, load_rulebook
from rex_bt.world.geometry import Cuboid

SITE = Cuboid((0.0, 0.0, -2.0), (1.5, 1.5, 0.0))
OPENING = Cuboid((0.0, 0.5, -1.8), (1.5, 0.8, 0.0))
def _openings(rules: Rulebook, **changes: object) -> Rulebook:
    """The rulebook with its openings section changed."""
    return replace(rules, openings=replace(rules.openings, **changes))  # type: ignore[arg-type]


RULES = _openings(load_rulebook("keyhole"), margin_m=0.02)


def test_a_bench_reaches_the_surface_one_margin_past_the_soil() -> None:
    """The bench holds the soil the link met, a margin wider and deeper, up to the ground."""
    soil = Cuboid((0.2, 0.8, -0.3), (0.4, 0.9, -0.1))
    bench = plan_bench("flange", soil, OPENING, SITE, RULES, "secondary", False)
    assert isinstance(bench, Bench)
    assert bench.volume.lo == pytest.approx((0.18, 0.78, -0.32))
    assert bench.volume.hi == pytest.approx((0.42, 0.92, 0.0))
    assert bench.tool == "secondary" and "flange" in bench.reason


def test_a_bench_is_never_narrower_than_the_tool_and_grows_away_from_the_opening() -> None:
    """Soil 4 cm wide on the +y side gives a bench the tool's 20 cm wide, reaching outward."""
    soil = Cuboid((0.2, 0.8, -0.3), (0.4, 0.84, -0.1))
    bench = plan_bench("flange", soil, OPENING, SITE, RULES, "secondary", False, "+y",
                       (0.2, 0.2))
    assert isinstance(bench, Bench)
    assert abs(bench.volume.lo[1] - 0.78) < 1e-12 and abs(bench.volume.size[1] - 0.2) < 1e-12


def test_the_auger_cuts_a_bench_inside_the_site_and_the_air_knife_one_past_its_edge() -> None:
    """Past the site's footprint (soil no scan has seen) or in a zone, the air knife cuts."""
    inside = Cuboid((0.2, 0.8, -0.3), (0.4, 0.9, -0.1))
    past = Cuboid((-0.05, 0.8, -0.3), (0.1, 0.9, -0.1))
    auger = plan_bench("telescope", inside, OPENING, SITE, RULES, "primary", False)
    knife = plan_bench("telescope", past, OPENING, SITE, RULES, "primary", False)
    zoned = plan_bench("telescope", inside, OPENING, SITE, RULES, "primary", True)
    assert isinstance(auger, Bench) and auger.tool == "primary"
    assert isinstance(knife, Bench) and knife.tool == "secondary" and "site's edge" in knife.reason
    assert isinstance(zoned, Bench) and zoned.tool == "secondary"


def test_no_bench_deeper_or_wider_than_the_rulebook_allows() -> None:
    """Soil below openings.max_depth, or farther out than openings.max_widen, gets a reason."""
    deep = Cuboid((0.2, 0.8, -1.2), (0.4, 0.9, -0.1))
    wide = Cuboid((0.2, 0.8, -0.3), (0.4, 1.4, -0.1))
    too_deep = plan_bench("flange", deep, OPENING, SITE, RULES, "secondary", False)
    too_wide = plan_bench("flange", wide, OPENING, SITE, RULES, "secondary", False)
    assert too_deep == ("the flange meets soil 47 in deep, deeper than a bench may go "
                        "(openings.max_depth 36 in)")
    assert too_wide == ("the flange would need the opening 24 in wider, more than "
                        "openings.max_widen (12 in)")


def test_the_tools_own_shank_is_widened_at_any_depth_only_with_widen_shank() -> None:
    """The lance against a deep wall gets a bench with openings.widen_shank, a reason without."""
    deep = Cuboid((0.2, 0.8, -1.2), (0.4, 0.9, -0.1))
    shank = plan_bench("secondary", deep, OPENING, SITE, RULES, "secondary", False)
    off = plan_bench("secondary", deep, OPENING, SITE, _openings(RULES, widen_shank=False),
                     "secondary", False)
    assert isinstance(shank, Bench) and shank.volume.lo[2] == pytest.approx(-1.22)
    assert isinstance(off, str) and "deeper than a bench may go" in off
