"""The tolerance zone: no primary command is ever sent inside a known object's zone."""

from __future__ import annotations

from typing import Any

import pytest

import rex_bt.strategies
from rex_bt.knowledge.rulebook import load_rulebook
from rex_bt.record.events import Event
from rex_bt.run.config import RunConfig
from rex_bt.run.runner import run_scenario
from rex_bt.safety.interrupted import zone_violation
from rex_bt.world.geometry import Cuboid
from rex_bt.world.scenario import load_scenario_text
from rex_bt.world.worldgen import generate_world_text
from tests.safety_fixtures import paper


class ZoneWatch:
    """Checks every primary `command` against the world model of the moment."""

    def __init__(self, width_m: float) -> None:
        self.width_m = width_m
        self.ctx: Any = None
        self.checked = 0
        self.violations: list[str] = []
        self.refused: list[Event] = []

    def on_tick(self, ctx: Any) -> None:
        """Hold the run's context (the same object for the whole run)."""
        self.ctx = ctx

    def __call__(self, event: Event) -> None:
        """Check a primary command's volume against every known object's zone."""
        if event.kind == "guard" and event.data.get("guard") == "tolerance zone":
            self.refused.append(event)
        if event.kind != "command" or event.data["tool"] != "primary":
            return
        v = event.data["volume"]
        volume = Cuboid((v["min_x"], v["min_y"], v["min_z"]), (v["max_x"], v["max_y"], v["max_z"]))
        self.checked += 1
        why = zone_violation(volume.inflated(-1e-6), self.ctx.model, self.width_m)
        if why is not None:
            self.violations.append(why)


@pytest.mark.parametrize("rules", ["paper1985", "modern_18in"])
@pytest.mark.parametrize("seed", [1, 2, 3])
def test_no_primary_command_enters_a_tolerance_zone_over_random_worlds(rules: str,
                                                                       seed: int) -> None:
    """Over random worlds and both shipped rulebooks, every primary command keeps out of zones."""
    scenario = load_scenario_text(generate_world_text(seed, obstructions=1 + seed % 3),
                                  f"<random {seed}>")
    watch = ZoneWatch(load_rulebook(rules).tolerance_zone.width_m)
    run_scenario(scenario, RunConfig(rules=rules), listeners=(watch,), on_tick=watch.on_tick)
    assert watch.violations == []


def test_the_send_refuses_what_the_strategy_failed_to_subtract(
        monkeypatch: pytest.MonkeyPatch) -> None:
    """With a strategy gone wrong, Operate refuses each primary command; the air knife digs."""
    original = rex_bt.strategies.Strategy.commands

    def broken(self, domain, heading, element_m, model, zones, tally, scope):  # type: ignore[no-untyped-def]
        if zones:  # the primary's pieces: the whole site, zones and all
            return [rex_bt.strategies.Piece(model.site, heading)]
        return original(self, domain, heading, element_m, model, zones, tally, scope)

    monkeypatch.setattr(rex_bt.strategies.Strategy, "commands", broken)
    watch = ZoneWatch(load_rulebook().tolerance_zone.width_m)
    result = run_scenario(paper(), listeners=(watch,), on_tick=watch.on_tick)
    assert watch.refused and watch.checked == 0, "nothing destructive was sent"
    assert result.outcome == "exposed" and result.stats.strikes == 0
    fallbacks = [s for s in result.steps if s.rule.startswith("fallback::")]
    assert [s.rule for s in fallbacks[:4]] == ["fallback::primary_to_secondary"] * 4  # no pose
    assert [s.region for s in fallbacks[:4]] == [
        "top slice", "origin corner", "far corner along x", "middle"]
    assert all("(refused: the primary command" in s.reason for s in fallbacks[:4])
    assert result.stats.primary_pct == 0.0  # every primary region went to the air knife


def test_zone_width_is_a_rule() -> None:
    """The paper's rulebook has no zone; the shipped modern one an 18 in zone."""
    assert load_rulebook().tolerance_zone.width_m == 0.0
    assert load_rulebook("modern_18in").tolerance_zone.width_m == pytest.approx(18 * 0.0254)
