"""Operate and the risk budget (issue 29): what the budget hands the air knife, and its cost."""

from __future__ import annotations

import functools
import re
from importlib import resources

from rex_bt.knowledge.rulebook import Rulebook, parse_rulebook
from rex_bt.record.results import RunResult
from rex_bt.run.config import RunConfig
from rex_bt.run.runner import run_scenario
from rex_bt.world.scenario import load_scenario_text
from rex_bt.world.worldgen import generate_world_text


def _keyhole(budget: float) -> Rulebook:
    text = resources.files("rex_bt.knowledge").joinpath("keyhole.yaml").read_text()
    text = re.sub(r"max_strike_probability: [0-9.]+", f"max_strike_probability: {budget!r}", text)
    return parse_rulebook(text, f"keyhole, budget {budget:g}")


@functools.cache
def _run(world_seed: int, budget: float) -> RunResult:
    scenario = load_scenario_text(generate_world_text(world_seed, ground="realistic"),
                                  f"<random realistic world {world_seed}>")
    return run_scenario(scenario, RunConfig(rules=_keyhole(budget), seed=21, strategy="volume"))


def test_the_budget_mounts_the_air_knife_only_for_work_it_can_do() -> None:
    """Seed 39's top slice, which the air knife cannot work either, costs one tool change more.

    Without the check every alternative the failure led to changed tools twice (14 changes
    against 6, 12 min more). Without a budget the auger works that slice (since its clearance
    allows a cut ending on a zone's face); under it, the swap of tools is the one change more.
    """
    free, kept = _run(39, 1.0), _run(39, 0.01)
    assert kept.stats.predicted_strike_risk <= 0.01
    assert [s.rule for s in free.steps if s.region == "top slice"] == ["prim_ex_plan::top_slice"]
    assert kept.stats.tool_changes <= free.stats.tool_changes + 1
