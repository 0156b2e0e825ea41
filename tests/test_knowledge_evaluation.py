"""Evaluation: each transition names the rule that enabled it, and the stop names its outcome."""

from __future__ import annotations

import tempfile
from pathlib import Path

from knowledge_fixtures import dry_run

from rex_bt.knowledge.evaluation import Transition
from rex_bt.knowledge.planning import Planner, ToolSizes
from rex_bt.knowledge.rulebook import load_rulebook
from rex_bt.record.tally import Tally
from rex_bt.world.geometry import Cuboid
from rex_bt.world.units import IN_M
from rex_bt.world.worldgen import generate_world_text
from rex_bt.world_model.model import WorldModel
from rex_bt.world_model.objects import Domain


def _transitions(world: str) -> list[Transition]:
    seen: list[Transition] = []
    dry_run(world, on_transition=seen.append)
    return seen


def test_the_paper_example_transitions_name_their_rules() -> None:
    """Preplan scans, each evaluation names its rule, and the stop is `stop::exposed`."""
    got = [(t.path, t.rule) for t in _transitions("paper_example.yaml")]
    assert got == [
        ("scan", "preplan::always_scan"),
        ("primary", "scan_eval::target_known"),
        ("scan", "prim_eval::top_slice_rescan"),
        ("primary", "scan_eval::target_known"),
        ("primary", "prim_eval::next"),
        ("primary", "prim_eval::next"),
        ("secondary", "prim_eval::next"),
        ("secondary", "sec_ex_eval::next"),
        ("secondary", "sec_ex_eval::next"),
        ("secondary", "sec_ex_eval::next"),
        ("stop", "stop::exposed"),
    ]


def test_a_target_too_deep_stops_not_found_by_rule_2() -> None:
    """Scan, scan again, top slice, rescan, then `scan_eval::not_found` after two scans."""
    seen = _transitions("too_deep.yaml")
    assert [t.rule for t in seen] == [
        "preplan::always_scan", "scan_eval::scan_again", "scan_eval::top_slice_then_scan",
        "prim_eval::top_slice_rescan", "scan_eval::not_found",
    ]
    assert seen[-1].outcome == "not_found" and "after 3 scans" in seen[-1].reason


def test_an_unreachable_target_stops_naming_the_length_left() -> None:
    """Where no rule reaches the target, the stop is `stop::unreachable` with the metres left."""
    with tempfile.TemporaryDirectory() as tmp:
        world = Path(tmp) / "random_11.yaml"
        world.write_text(generate_world_text(11, obstructions=2))
        last = _transitions(str(world))[-1]
    assert (last.path, last.rule, last.outcome) == ("stop", "stop::unreachable", "unreachable")
    assert "no rule can clear the target along" in last.reason


def test_scans_cover_the_whole_footprint_from_the_floor() -> None:
    """The first scan is of the top surface; after a top slice, of the slice's floor down."""
    site = Cuboid((0.0, 0.0, -60 * IN_M), (60 * IN_M, 48 * IN_M, 0.0))
    model = WorldModel(site, "target")
    planner = Planner(load_rulebook(), ToolSizes((0.3,) * 3, (0.15,) * 3, 0.15), Tally())
    first = planner.plan_scan(model, 0.1)
    assert (first.activity, first.region, first.rule) == ("scan", "top surface", "scan_plan::site")
    assert first.domain == site
    floor_z = -20 * IN_M
    slice_box = Cuboid((0.0, 0.0, floor_z), (60 * IN_M, 48 * IN_M, 0.0))
    model.domains.append(Domain("top slice", "primary", slice_box, "down", "completed", "r"))
    again = planner.plan_scan(model, 0.1)
    assert again.region == "top slice floor" and "from 20 in down" in again.reason
    assert again.domain == Cuboid(site.lo, (60 * IN_M, 48 * IN_M, floor_z))
