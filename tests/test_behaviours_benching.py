"""Tests of rex_bt.behaviours.benching: a link grazing the hole gets a bench, then work goes on."""

from dataclasses import replace
from pathlib import Path

from rex_bt.knowledge.rulebook import Rulebook, load_rulebook
from rex_bt.run.config import RunConfig
from rex_bt.run.runner import run_scenario
from rex_bt.world.scenario import load_scenario

DEEP = Path(__file__).resolve().parents[1] / "worlds" / "deep_flange.yaml"


def _openings(rules: Rulebook, **changes: object) -> Rulebook:
    """The rulebook with its openings section changed."""
    return replace(rules, openings=replace(rules.openings, **changes))  # type: ignore[arg-type]


def test_a_flange_grazing_the_hole_is_benched_and_the_target_exposed() -> None:
    """On the 7 ft site the flange meets the soil; keyhole benches the top and exposes the pipe."""
    result = run_scenario(load_scenario(DEEP), RunConfig(rules="keyhole"))
    benches = [s for s in result.steps if s.rule == "openings::bench"]
    assert result.outcome == "exposed" and result.stats.true_exposed
    assert benches and all("grazes the soil" in s.reason for s in benches)
    assert result.stats.benches == len(benches)


def test_without_openings_widen_the_same_site_is_unreachable() -> None:
    """The same run with `openings.widen: false` ends unreachable on the flange's graze."""
    rules = _openings(load_rulebook("keyhole"), widen=False)
    result = run_scenario(load_scenario(DEEP), RunConfig(rules=rules))
    assert result.outcome == "unreachable" and "flange - soil" in result.reason
    assert result.stats.benches == 0
