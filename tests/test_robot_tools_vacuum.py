"""The vacuum excavator (issue 23): a third excavating tool, added as one registry row.

Its world (worlds/vacuum_keyhole.yaml, realistic ground) under the keyhole rulebook with
`keyhole.non_destructive_tool: vacuum` must truly expose the target with no strike, the vacuum
doing the non-destructive work; without the rule, or without a vacuum on the truck, the air
knife does it as before.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from rex_bt.record.results import RunResult
from rex_bt.report import format_report
from rex_bt.run.config import RunConfig
from rex_bt.run.runner import run_scenario
from rex_bt.run.state import load_state
from rex_bt.safety.faults import with_faults
from rex_bt.viz.markers import TRAIL_PATH, Markers
from rex_bt.viz.page import legend_html
from rex_bt.viz.plot import tool_rows
from rex_bt.world.scenario import load_scenario, load_scenario_text
from robot.clearance import Box
from robot.tools import vacuum
from robot.tools.registry import TOOLS

ROOT = Path(__file__).resolve().parent.parent
WORLD = ROOT / "worlds" / "vacuum_keyhole.yaml"
RULES = str(ROOT / "worlds" / "rulebooks" / "keyhole_vacuum.yaml")


@pytest.fixture(scope="module")
def vacuum_run() -> RunResult:
    """The vacuum world under the rulebook that gives the vacuum the non-destructive work."""
    return run_scenario(load_scenario(WORLD), RunConfig(rules=RULES))


def test_the_vacuum_is_non_destructive_faster_than_the_air_knife_with_its_own_head() -> None:
    """Its registry row: harmless to what it touches, a higher rate, a wider element."""
    vac, knife = TOOLS["vacuum"], TOOLS["secondary"]
    assert vac.excavator is not None and knife.excavator is not None
    assert not vac.destructive and not vac.fitted and vac.label == "vacuum excavator"
    assert vac.excavator.rate_m3_s > knife.excavator.rate_m3_s
    assert vac.excavator.reach_m != knife.excavator.reach_m


def test_the_vacuum_planner_tiles_the_volume() -> None:
    """The vacuum's passes down through a volume add up to it exactly, top layer first."""
    volume = Box((0.0, 0.0, -0.6), (0.9, 0.6, 0.0), "v")
    plans = vacuum.plan_passes(volume, "down", (0.2, 0.2, 0.15))
    assert sum(p.swept.volume_m3 for p in plans) == pytest.approx(volume.volume_m3)
    assert plans[0].swept.hi[2] == pytest.approx(0.0)


def test_keyhole_with_the_vacuum_truly_exposes_the_target_without_a_strike(
        vacuum_run: RunResult) -> None:
    """On the realistic ground: exposed, target >= 95 % bare, no strike, the vacuum's share > 0."""
    s = vacuum_run.stats
    assert vacuum_run.outcome == "exposed" and s.true_exposed
    assert s.target_exposed_pct is not None and s.target_exposed_pct >= 95.0
    assert s.strikes == 0
    assert s.removed_pct_by_tool is not None and s.removed_pct_by_tool["vacuum"] > 0.0
    assert s.removed_pct_by_tool["secondary"] == 0.0  # the air knife stays in the rack


def test_the_listing_names_the_vacuum_by_its_label(vacuum_run: RunResult) -> None:
    """Secondary steps and their reasons name the vacuum excavator; the statistics its share."""
    text = format_report(vacuum_run)
    assert "Secondary Excavation - trench zone 1, by the vacuum excavator" in text
    by_tool = next(line for line in text.splitlines() if line.startswith("  by tool"))
    assert "air knife 0.0 %" in by_tool and "vacuum excavator" in by_tool
    keyhole = [s.reason for s in vacuum_run.steps if s.rule.startswith("keyhole::")
               and s.activity == "secondary"]
    assert keyhole and all(r.startswith("vacuum excavator ") for r in keyhole)


def test_without_the_rule_the_air_knife_does_the_secondary_work() -> None:
    """The same world under `keyhole`: the vacuum rides along, unused; still exposed."""
    result = run_scenario(load_scenario(WORLD), RunConfig(rules="keyhole"))
    assert result.outcome == "exposed" and result.stats.strikes == 0
    assert result.stats.removed_pct_by_tool is not None
    assert result.stats.removed_pct_by_tool["vacuum"] == 0.0


def test_the_rule_without_a_vacuum_on_the_truck_keeps_the_air_knife() -> None:
    """A world that names no vacuum: the rule falls back to the air knife; no shares reported."""
    text = WORLD.read_text().replace("tools:\n  vacuum: {}", "")
    result = run_scenario(load_scenario_text(text, "no_vacuum.yaml"), RunConfig(rules=RULES))
    assert result.outcome == "exposed" and result.stats.removed_pct_by_tool is None
    assert "by the vacuum excavator" not in format_report(result)


def test_the_plot_and_the_viewer_show_the_vacuum_by_label_and_colour() -> None:
    """A timeline row once it worked; the viewer's legend and its trail take the row's colour."""
    assert tool_rows([("vacuum", 0.0, 1.0)])[-1] == "vacuum"
    assert "tool trail: vacuum excavator" in legend_html()
    sink = _TrailSink()
    Markers(sink).motion(np.array([[0.0, 0.0, 0.0], [0.0, 1.0, 0.0]]), 1.0, "vacuum")
    assert sink.colours == [int(TOOLS["vacuum"].colour[1:], 16)]


class _TrailSink:
    """Keeps the colour of each trail drawn."""

    def __init__(self) -> None:
        self.colours: list[int] = []

    def replace(self, path: str, geometry: Any, material: Any, t_s: float) -> None:
        if path == TRAIL_PATH:
            self.colours.append(geometry.material.color)


def test_a_run_halted_while_the_vacuum_works_resumes_from_its_state_file(
        tmp_path: Path, vacuum_run: RunResult) -> None:
    """Stopped with the vacuum mounted (17 min in), saved and resumed: it ends as unbroken."""
    state = tmp_path / "run.state"
    scenario = with_faults(load_scenario(WORLD), ["stop@1020s"])
    halted = run_scenario(scenario, RunConfig(rules=RULES, state_path=state))
    assert halted.outcome == "halted"
    saved = load_state(state)
    assert saved.ctx.machine.tool == "vacuum"
    resumed = run_scenario(saved.ground.scenario, RunConfig.resuming(saved))
    assert (resumed.outcome, resumed.stats.strikes) == ("exposed", 0)
    assert resumed.stats.removed_pct_by_tool == vacuum_run.stats.removed_pct_by_tool
    assert [s.rule for s in resumed.steps] == [s.rule for s in vacuum_run.steps]


def test_when_the_auger_fails_the_rules_non_destructive_tool_carries_on() -> None:
    """health.primary: secondary hands the auger's work to the vacuum where the rule names it."""
    scenario = with_faults(load_scenario(WORLD), ["primary_fault@670s-5000s"])
    result = run_scenario(scenario, RunConfig(rules=RULES))
    fault = next(s for s in result.steps if s.activity == "fault")
    assert fault.reason.startswith("the auger reported a fault; the vacuum carries on")
    assert result.outcome == "exposed" and result.stats.strikes == 0
    assert result.stats.removed_pct_by_tool is not None
    assert result.stats.removed_pct_by_tool["secondary"] == 0.0


def test_work_over_the_risk_budget_goes_to_the_rules_non_destructive_tool(
        tmp_path: Path) -> None:
    """Auger layers over a 0.1 % strike-risk budget go to the vacuum, and the run says so.

    The slit is off, so the auger's trench holds risk to hand over. The budget checks that the
    vacuum can work each piece from the stowed arm; the tolerance zones are the destructive
    tool's, so none is refused for keeping 6 in from the water line (layers 2 / 3 and 2 / 4 were,
    and the auger's four fallbacks ran before the secondary activity took them).
    """
    rules = tmp_path / "tight.yaml"
    text = Path(RULES).read_text().replace("max_strike_probability: 0.01",
                                           "max_strike_probability: 0.001")
    rules.write_text(text.replace("  slit: true", "  slit: false"))
    result = run_scenario(load_scenario(WORLD), RunConfig(rules=str(rules)))
    handed = [s for s in result.steps if s.rule == "risk::budget"]
    assert len(handed) >= 3 and all("the vacuum excavator works it" in s.reason for s in handed)
    assert not [s for s in result.steps if "cannot work" in s.reason]
    assert not any(s.rule.startswith("fallback::") for s in result.steps)
    assert result.outcome == "exposed" and result.stats.strikes == 0
    assert result.stats.removed_pct_by_tool is not None
    assert result.stats.removed_pct_by_tool["secondary"] == 0.0


def test_with_the_slits_the_trench_keeps_a_tight_budget_without_handing_over(
        tmp_path: Path) -> None:
    """The slit and the cross slit cut first by the vacuum: 0.1 % kept, no layer handed over."""
    rules = tmp_path / "tight.yaml"
    rules.write_text(Path(RULES).read_text().replace("max_strike_probability: 0.01",
                                                     "max_strike_probability: 0.001"))
    result = run_scenario(load_scenario(WORLD), RunConfig(rules=str(rules)))
    assert any(s.region == "cross slit, by the vacuum excavator" for s in result.steps)
    assert not any(s.rule == "risk::budget" for s in result.steps)
    assert result.stats.predicted_strike_risk <= 0.001
    assert result.outcome == "exposed" and result.stats.strikes == 0
