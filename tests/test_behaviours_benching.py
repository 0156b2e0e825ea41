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


def test_a_bench_serves_the_hole_below_so_the_deep_site_needs_few() -> None:
    """Benches cut for the whole stretch of a hole: the 7 ft site needs at most 8 (was 18)."""
    result = run_scenario(load_scenario(DEEP), RunConfig(rules="keyhole"))
    assert result.outcome == "exposed" and result.stats.true_exposed
    assert 1 <= result.stats.benches <= 8


def test_openings_max_per_domain_caps_the_benches_of_one_domain() -> None:
    """With at most one bench per operating domain the run cuts fewer benches than without."""
    rules = load_rulebook("keyhole")
    capped = run_scenario(load_scenario(DEEP), RunConfig(rules=_openings(rules, max_per_domain=1)))
    free = run_scenario(load_scenario(DEEP), RunConfig(rules=_openings(rules, max_per_domain=0)))
    assert 1 <= capped.stats.benches < free.stats.benches
