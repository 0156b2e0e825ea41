"""The keyhole rulebook and planner (issue 12): the exposure trench, tool by tool, explained."""

from __future__ import annotations

from functools import cache
from pathlib import Path

import pytest

from rex_bt.knowledge.rulebook import load_rulebook
from rex_bt.record.results import RunResult
from rex_bt.run.config import RunConfig
from rex_bt.run.runner import run_scenario, run_world
from rex_bt.world.geometry import Cuboid
from rex_bt.world.scenario import load_scenario_text
from rex_bt.world.worldgen import generate_world_text

REPO = Path(__file__).resolve().parents[1]


@cache
def _run(world: str, strategy: str = "volume") -> RunResult:
    return run_world(REPO / world, RunConfig(rules="keyhole", strategy=strategy))


def test_rulebook_picks_the_keyhole_planner() -> None:
    """`--rules keyhole` names the keyhole planner and blends motions; the paper's stays default."""
    rules = load_rulebook("keyhole")
    assert (rules.planner, rules.motion.blend_waypoints) == ("keyhole", True)
    assert load_rulebook(None).planner == "paper1985"


def test_paper_example_meets_the_soil_target() -> None:
    """Paper example: exposed, no strike, at most 20 % of the site and 1.8x the floor."""
    result = _run("worlds/paper_example.yaml")
    s = result.stats
    assert result.outcome == "exposed" and s.strikes == 0 and s.target_exposed_pct == 100.0
    assert s.floor_pct is not None
    assert s.excavated_pct <= 20.0 and s.excavated_pct <= 1.8 * s.floor_pct
    assert s.primary_pct >= 60.0 and s.tool_changes == 2


def test_every_decision_keeps_its_rule_and_reason() -> None:
    """The listing names a keyhole rule and gives a reason at every trench step, SELP included."""
    steps = _run("worlds/paper_example.yaml").steps
    rules = [s.rule for s in steps]
    assert "keyhole::trench_layer" in rules and "keyhole::probe" in rules
    assert "keyhole::selp_around" in rules and "keyhole::selp_beneath" in rules
    work = [s for s in steps if s.activity in ("primary", "secondary")]
    assert all(s.rule.startswith("keyhole::") and len(s.reason) > 20 for s in work)
    kinds = [s.activity for s in work]
    assert kinds == sorted(kinds)  # all auger work before any air knife: one change between


def test_field_case_within_twenty_minutes() -> None:
    """Field case (3 x 4 x 4 ft): exposed with no strike in at most 20 simulated minutes."""
    result = _run("worlds/rex_field.yaml")
    assert result.outcome == "exposed" and result.stats.strikes == 0
    assert result.stats.sim_time_s <= 20 * 60


@pytest.mark.slow
@pytest.mark.parametrize("strategy", ["element", "sequence"])
def test_control_strategies_dig_the_same_trench(strategy: str) -> None:
    """Element and sequence control expose the paper's target with volume control's excavation."""
    volume = _run("worlds/paper_example.yaml").stats
    other = _run("worlds/paper_example.yaml", strategy)
    assert other.outcome == "exposed" and other.stats.strikes == 0
    assert other.stats.excavated_pct == pytest.approx(volume.excavated_pct, abs=0.5)
    assert other.stats.clips > volume.clips and other.stats.passed > volume.passed


@pytest.mark.slow
@pytest.mark.parametrize("world", ["worlds/keyhole_narrow_cable.yaml",
                                   "worlds/keyhole_shallow_beside.yaml",
                                   "worlds/rock_over_target.yaml"])
def test_hard_worlds_are_exposed(world: str) -> None:
    """A shallow cable across a narrow site, shallow lines beside, a rock over the target."""
    result = _run(world)
    assert result.outcome == "exposed", result.reason
    assert result.stats.strikes == 0 and result.stats.target_exposed_pct == 100.0
    assert result.stats.primary_pct > 40.0  # the auger works beside and above shallow lines


class _ZoneWatch:
    """Records every primary command volume with the believed objects' zones at that time."""

    def __init__(self) -> None:
        self.entered: list[str] = []
        self.checked = 0
        self._seen: set[int] = set()

    def __call__(self, ctx) -> None:  # type: ignore[no-untyped-def]
        decision = ctx.decision
        if decision is None or decision.activity != "primary" or id(ctx.pieces) in self._seen:
            return
        self._seen.add(id(ctx.pieces))
        width = ctx.knowledge.rules.tolerance_zone.width_m
        for piece in ctx.pieces:
            self.checked += 1
            for name, obj in ctx.model.objects.items():
                zone: Cuboid = obj.envelope.inflated(width - 1e-6)
                if piece.volume.overlaps(zone):
                    self.entered.append(f"{decision.region} enters {name}'s zone")


@pytest.mark.slow
@pytest.mark.parametrize("seed", [11, 14, 17])
def test_random_worlds_auger_outside_zones_and_never_below_floor(seed: int) -> None:
    """Random worlds: the auger never enters a believed zone; an exposing run removes >= floor."""
    scenario = load_scenario_text(generate_world_text(seed), f"<random {seed}>")
    watch = _ZoneWatch()
    result = run_scenario(scenario, RunConfig(rules="keyhole", seed=seed), on_tick=watch)
    assert watch.checked > 0 and watch.entered == []
    assert result.stats.strikes == 0
    if result.outcome == "exposed":
        assert result.stats.floor_pct is not None
        assert result.stats.excavated_pct >= result.stats.floor_pct


def test_unknown_planner_is_one_clear_line() -> None:
    """A rulebook naming a planner that does not exist says which ones do."""
    from rex_bt.errors import RulebookError
    from rex_bt.knowledge.rulebook import parse_rulebook

    text = (REPO / "rex_bt/knowledge/keyhole.yaml").read_text().replace(
        "planner: keyhole", "planner: corners")
    with pytest.raises(RulebookError, match=r"x(:\d+)?: planner: expected one of paper1985, "
                                            r"keyhole, found the string 'corners'"):
        parse_rulebook(text, "x")


WIDE_AUGER = """
name: wide_auger
units: ft
site: {length_x: 5, width_y: 5, depth: 5}
tools:
  scanner: {head: [0.3 m, 0.3 m]}
  primary: {kind: auger, reach: [2 ft, 2 ft, 6 in], rate: 0.003 m3/s, tolerance: 6 in}
truck: {x: -0.9 m, y: 2.5, yaw: 0 deg}
objects:
  - name: gas_main
    role: target
    material: steel
    two_point: {from: [0, 2.5, 4], to: [5, 2.5, 4], section: [4 in, 4 in]}
    map: {uncertainty: 3 in}
"""


@pytest.mark.slow
def test_rescan_only_where_the_scanner_fits_and_the_view_tightens() -> None:
    """A 2 ft auger's trench holds a 1 ft scanner: it rescans from the floor instead of probing."""
    result = run_scenario(load_scenario_text(WIDE_AUGER, "<wide auger>"),
                          RunConfig(rules="keyhole"))
    rules = [s.rule for s in result.steps]
    assert "keyhole::rescan" in rules and "keyhole::probe" not in rules
    assert result.outcome == "exposed" and result.stats.strikes == 0
    paper = _run("worlds/paper_example.yaml")  # the 1 ft trench holds no 2 ft scanner
    assert "keyhole::rescan" not in [s.rule for s in paper.steps]
    assert any("no rescan: the scanner head" in s.reason for s in paper.steps)
