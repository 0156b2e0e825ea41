"""Strikes counted by cause (issue 13): undetected, misplaced, or the planner's own fault."""

from __future__ import annotations

import pytest
from sim_fixtures import FT, paper_example

from rex_bt.interface import ScanCommand, WorkCommand, WorkPass
from rex_bt.run.config import RunConfig
from rex_bt.run.runner import run_scenario
from rex_bt.sim import SimulatedSite
from rex_bt.world.geometry import Cuboid
from rex_bt.world.scenario import load_scenario_text
from rex_bt.world.worldgen import generate_world_text

# a primary pass straight down through the obstruction (x = 2.5 ft, 2.5 ft deep)
THROUGH_OBSTRUCTION = Cuboid((2.3 * FT, 1.0 * FT, -3.0 * FT), (2.7 * FT, 1.4 * FT, 0.0))


def _strike(site: SimulatedSite) -> dict[str, int]:
    site.send(WorkCommand("primary", "down", THROUGH_OBSTRUCTION,
                          (WorkPass(THROUGH_OBSTRUCTION, 5.0),)))
    site.advance(5.0)
    site.poll()
    metrics = site.metrics()
    assert metrics.strikes == 1
    return metrics.strikes_by_cause


def test_a_strike_on_what_no_scan_reported_is_undetected() -> None:
    """Never scanned, never believed: the strike is the sensing's failure, `undetected`."""
    assert _strike(SimulatedSite(paper_example(), 0))["undetected"] == 1


def test_a_strike_on_a_reported_object_outside_the_belief_is_misplaced() -> None:
    """Reported by a scan, but hit where nothing was believed: `misplaced`."""
    site = SimulatedSite(paper_example(), 0)
    site.send(ScanCommand(site.scenario.site.bounds, ("radar",), 0.1, 1.0))
    site.advance(1.0)
    assert site.poll() is not None
    site.watch_beliefs(lambda: ())
    assert _strike(site)["misplaced"] == 1


def test_a_strike_inside_a_believed_envelope_is_the_planners() -> None:
    """Hit inside what the supervisor believed might be there: `planner`."""
    site = SimulatedSite(paper_example(), 0)
    water = next(o for o in site.truth.objects if o.name == "obstruction")
    site.watch_beliefs(lambda: (water.bounds.inflated(0.05),))
    assert _strike(site) == {"planner": 1, "misplaced": 0, "undetected": 0}


@pytest.mark.slow
@pytest.mark.parametrize("seed", [21, 26])
def test_no_strike_is_the_planners_on_random_realistic_worlds(seed: int) -> None:
    """On random realistic worlds every strike is a sensing failure, never the planner's."""
    world = load_scenario_text(generate_world_text(seed, ground="realistic"), f"random {seed}")
    s = run_scenario(world, RunConfig(strategy="volume", rules="improved", seed=seed)).stats
    assert s.strikes_planner == 0
    assert s.strikes_undetected + s.strikes_misplaced == s.strikes
