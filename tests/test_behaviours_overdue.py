"""A late report is waited for in steps; one far past its command's planned end is a fault."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import Any, cast

import pytest

from rex_bt.behaviours import overdue
from rex_bt.errors import GroundError
from rex_bt.interface import MonitoredGround, Report
from rex_bt.run.build import simulated_ground
from rex_bt.run.config import RunConfig
from rex_bt.run.runner import run_scenario
from rex_bt.world.scenario import load_scenario
from rex_bt.world.scenario_types import Scenario

ROOT = Path(__file__).resolve().parent.parent


class LateGround:
    """The simulator, but each report reaches the supervisor `late_s` after it is ready."""

    def __init__(self, inner: MonitoredGround, late_s: float) -> None:
        self.inner, self.late_s = inner, late_s
        self._held: tuple[Report, float] | None = None

    def __getattr__(self, name: str) -> Any:
        """Everything but `poll` is the simulator's own."""
        return getattr(self.inner, name)

    def poll(self) -> Report | None:
        """The inner report, once the ground's clock is `late_s` past when it was ready."""
        if self._held is None:
            report = self.inner.poll()
            if report is not None:
                self._held = (report, self.inner.now_s + self.late_s)
        if self._held is not None and self.inner.now_s >= self._held[1]:
            report, self._held = self._held[0], None
            return report
        return None


def _late(late_s: float):  # type: ignore[no-untyped-def]
    def make(world: Scenario, seed: int) -> MonitoredGround:
        return cast(MonitoredGround, LateGround(simulated_ground(world, seed), late_s))
    return make


def test_the_wait_is_the_planned_rest_then_steps() -> None:
    """Before the planned end the run waits the rest, after it in steps, never past the tick."""
    assert overdue.wait_s(5.0, 2.0) == 2.0
    assert overdue.wait_s(5.0, 0.0) == overdue.LATE_STEP_S
    assert overdue.wait_s(0.1, -3.0) == 0.1


def test_a_report_past_the_limit_is_a_fault() -> None:
    """A report more than the limit late raises a ground error saying how late."""
    overdue.check("command", -overdue.OVERDUE_AFTER_S)
    with pytest.raises(GroundError, match="61 s overdue"):
        overdue.check("command", -61.0)


def test_a_run_on_a_slow_ground_waits_and_still_exposes_the_target() -> None:
    """Reports 4 s late: the same steps and outcome, the lateness added to the clock."""
    scenario = load_scenario(ROOT / "worlds" / "paper_example.yaml")
    config = RunConfig(rules="paper1985")
    prompt = run_scenario(scenario, config)
    slow = run_scenario(scenario, replace(config, ground=_late(4.0)))
    assert slow.outcome == "exposed" and slow.stats.true_exposed
    assert [s.region for s in slow.steps] == [s.region for s in prompt.steps]
    assert slow.stats.sim_time_s > prompt.stats.sim_time_s + 4.0 * prompt.stats.passed / 2 - 1


def test_a_ground_that_stops_reporting_halts_the_run_saying_why() -> None:
    """A report that never comes halts the run a minute past the planned end, with the reason."""
    scenario = load_scenario(ROOT / "worlds" / "paper_example.yaml")
    result = run_scenario(scenario, RunConfig(rules="paper1985", ground=_late(1e9)))
    assert result.outcome == "halted" and "overdue" in result.reason
    assert result.stats.sim_time_s < 300.0  # the first scan, plus the minute's wait
