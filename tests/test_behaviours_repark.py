"""Tests of the re-park fallback (issue 24): stow, move the truck, re-register, go on."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import py_trees
import pytest

from rex_bt.interface import MonitoredGround
from rex_bt.record.event_kinds import MotionEvent, StepEvent, TruckMoveEvent
from rex_bt.record.events import Event
from rex_bt.run.build import simulated_ground
from rex_bt.run.config import RunConfig
from rex_bt.run.runner import run_scenario
from rex_bt.run.trees import create_rex_tree
from rex_bt.sim.site import SimulatedSite
from rex_bt.world.scenario import load_scenario_text
from rex_bt.world.scenario_types import Scenario

PAPER = (Path(__file__).resolve().parent.parent / "worlds" / "paper_example.yaml").read_text()
FIXED = "truck: {x: -0.9 m, y: 2.5, yaw: 0 deg}"


def _far(region: str = "{x: [-1.5 m, -0.8 m], y: [1.5, 3.5]}") -> Scenario:
    """The paper example with its truck 9 m off, free to re-park in `region`."""
    return load_scenario_text(PAPER.replace(FIXED, (
        "truck: {x: -9 m, y: 2.5, yaw: 0 deg, movable: true, region: " + region
        + ", move_time: 10 min}"), 1), "far_movable.yaml")


def _run(scenario: Scenario) -> tuple[object, list[Event], list[SimulatedSite]]:
    events: list[Event] = []
    grounds: list[SimulatedSite] = []

    def ground(world: Scenario, seed: int) -> MonitoredGround:
        site = simulated_ground(world, seed)
        assert isinstance(site, SimulatedSite)
        grounds.append(site)
        return site

    result = run_scenario(scenario, replace(RunConfig(guards=False), ground=ground),
                          listeners=[events.append])
    return result, events, grounds


def test_only_a_movable_truck_gets_the_move_in_its_tree() -> None:
    """Fixed: no move; movable: each activity moves the truck just before `unreachable`."""
    assert "from elsewhere" not in py_trees.display.ascii_tree(create_rex_tree())
    text = py_trees.display.ascii_tree(create_rex_tree(movable=True))
    for activity in ("Secondary", "Primary", "Scan"):
        block = text.split(f"{activity} alternatives", 1)[1]
        assert block.index(f"{activity} from elsewhere") < block.index(
            f"{activity} unreachable")


def test_a_truck_parked_out_of_reach_moves_once_and_the_run_exposes_the_target() -> None:
    """9 m off the scan is unreachable; moved into its region, the run goes on to `exposed`."""
    result, events, grounds = _run(_far())
    assert result.outcome == "exposed" and result.stats.strikes == 0  # type: ignore[attr-defined]
    moves = [e for e in events if isinstance(e.payload, TruckMoveEvent)]
    assert len(moves) == 1
    move = moves[0].payload
    assert isinstance(move, TruckMoveEvent)
    x_m, y_m, _ = move.to_pose
    assert move.from_pose == (-9.0, 0.762, 0.0) and -1.5 <= x_m <= -0.8 and 0.45 <= y_m <= 1.07
    assert grounds[0].base_pose == pytest.approx(move.to_pose, abs=1e-6)  # the ground was told
    steps = [e.payload for e in events if isinstance(e.payload, StepEvent)]
    line = next(s for s in steps if s.rule == "fallback::repark")
    assert line.activity == "scan" and line.reason.startswith(
        "scanner cannot work the top surface (unreachable), from where the truck is; the reach "
        "map and a plan show the scanner works it from x ")
    assert line.reason.endswith("stow the arm, move the truck (10 min), re-register the site "
                                "from there and go on")
    after = [e for e in events if isinstance(e.payload, MotionEvent) and e.t_s > moves[0].t_s]
    assert after and after[0].t_s >= moves[0].t_s + 600.0  # the move's time passed first


def test_a_region_no_reach_serves_from_ends_unreachable_with_the_advice() -> None:
    """A region 6.5 m off passes the load, but no place in it reaches: unreachable, as fixed."""
    result, events, _ = _run(_far("{x: [-7 m, -6.5 m], y: [1.5, 3.5]}"))
    assert result.outcome == "unreachable"  # type: ignore[attr-defined]
    assert not any(isinstance(e.payload, TruckMoveEvent) for e in events)
    assert "park the truck within" in result.reason  # type: ignore[attr-defined]
