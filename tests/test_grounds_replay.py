"""A second ground behind the seam: a recorded run played back gives the same listing.

The recording run uses the default ground (the simulator, through `rex_bt.run.build`); the
replay runs on `ReplayGround` alone. This module imports nothing from `rex_bt.sim`.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest

from rex_bt.grounds.replay import ReplayError, ReplayGround
from rex_bt.grounds.transcript import Transcript, TranscriptRecorder
from rex_bt.interface import MonitoredGround
from rex_bt.record.results import RunResult
from rex_bt.report.listing import format_listing
from rex_bt.run.build import simulated_ground
from rex_bt.run.config import RunConfig
from rex_bt.run.runner import run_scenario
from rex_bt.safety.faults import with_faults
from rex_bt.world.scenario import load_scenario, load_scenario_text
from rex_bt.world.scenario_types import Scenario

ROOT = Path(__file__).resolve().parent.parent
CASES = [  # world, rulebook, strategy, injected faults
    ("paper_example.yaml", "paper1985", "volume", ()),
    ("paper_example.yaml", "paper1985", "element", ("person@300s-400s", "primary_fault@900s")),
    ("twin_lines_locator.yaml", "keyhole", "volume", ()),
]


def _record(scenario: Scenario, config: RunConfig) -> tuple[RunResult, Transcript]:
    transcript = Transcript(scenario.source, config.seed)

    def recording(world: Scenario, seed: int) -> MonitoredGround:
        return TranscriptRecorder(simulated_ground(world, seed), transcript)

    return run_scenario(scenario, replace(config, ground=recording)), transcript


def _replay(scenario: Scenario, config: RunConfig, transcript: Transcript) -> RunResult:
    return run_scenario(scenario, replace(config, ground=lambda *_: ReplayGround(transcript)))


@pytest.mark.parametrize(("world", "rules", "strategy", "faults"), CASES,
                         ids=[f"{w}-{s}-{len(f)}faults" for w, _, s, f in CASES])


def test_a_replayed_run_lists_the_same_steps(world: str, rules: str, strategy: str,
                                             faults: tuple[str, ...]) -> None:
    """Played back from its transcript, a run takes the same steps, counts and outcome."""
    scenario = with_faults(load_scenario(ROOT / "worlds" / world), faults)
    config = RunConfig(strategy=strategy, rules=rules, seed=3)
    recorded, transcript = _record(scenario, config)
    replayed = _replay(scenario, config, transcript)
    assert format_listing(replayed) == format_listing(recorded)
    assert (replayed.outcome, replayed.reason) == (recorded.outcome, recorded.reason)
    mine, theirs = replayed.stats, recorded.stats
    for name in ("clips", "passed", "extensions", "sim_time_s", "tool_changes", "ticks"):
        assert getattr(mine, name) == getattr(theirs, name), name
    # what the supervisor's reports say it removed, against the soil grid's own count
    assert mine.excavated_pct == pytest.approx(theirs.excavated_pct, abs=1e-9)
    assert mine.primary_pct == pytest.approx(theirs.primary_pct, abs=1e-9)


def test_a_replay_knows_no_truth() -> None:
    """A ground with no oracle gives a result whose truth is unknown, and says so."""
    scenario = load_scenario(ROOT / "worlds" / "paper_example.yaml")
    config = RunConfig(rules="paper1985")
    recorded, transcript = _record(scenario, config)
    replayed = _replay(scenario, config, transcript)
    assert recorded.stats.target_exposed_pct is not None
    assert replayed.stats.target_exposed_pct is None and replayed.stats.true_exposed is None
    assert replayed.stats.min_clearance_m is None and replayed.stats.floor_pct is None
    assert replayed.as_json()["stats"]["target_exposed_pct"] is None


def test_a_run_that_departs_from_the_recording_is_refused() -> None:
    """A run that asks what the recording did not (a halt where a report came) is stopped."""
    scenario = load_scenario(ROOT / "worlds" / "paper_example.yaml")
    _, transcript = _record(scenario, RunConfig(strategy="volume", rules="paper1985"))
    ground = ReplayGround(transcript)
    ground.send(_first_scan(scenario))
    with pytest.raises(ReplayError, match="asked halt; the recording has report next"):
        ground.halt()


def _first_scan(scenario: Scenario):  # type: ignore[no-untyped-def]
    from rex_bt.interface import ScanCommand

    return ScanCommand(scenario.site.bounds, (), 0.0, 1.0)


def test_this_module_imports_no_simulator() -> None:
    """The seam's proof leans on no part of rex_bt.sim."""
    from test_layers import imported_modules

    assert not [m for m in imported_modules(Path(__file__)) if m.startswith("rex_bt.sim")]


def test_a_viewer_on_a_ground_with_no_truth_draws_no_ghost() -> None:
    """The recording of a replayed run draws the site and the belief, but no true objects."""
    from rex_bt.viz.recorder import Recorder

    scenario = load_scenario(ROOT / "worlds" / "paper_example.yaml")
    config = RunConfig(rules="paper1985")
    _, transcript = _record(scenario, config)
    recorder = Recorder()
    replayed = run_scenario(scenario, replace(config, ground=lambda *_: ReplayGround(transcript)),
                            listeners=(recorder,))
    assert replayed.outcome == "exposed"
    nodes = set(recorder.scene.nodes)
    assert "site/outline" in nodes and any(p.startswith("world_model/") for p in nodes)
    assert not [p for p in nodes if p.startswith("truth/objects/")]


def test_the_ground_is_told_of_every_free_move() -> None:
    """Stows and returns reach the ground as moves: a halted run's transcript has them."""
    scenario = with_faults(load_scenario(ROOT / "worlds" / "paper_example.yaml"),
                           ("person@300s-400s", "primary_fault@900s"))
    result, transcript = _record(scenario, RunConfig(strategy="element", rules="paper1985"))
    moves = [e for e in transcript.exchanges if e.kind == "move"]
    # at least: the stow for each tool change and the stow at the end
    assert len(moves) >= result.stats.tool_changes + 1
    assert transcript.exchanges[-1].kind == "move"  # the last stow, after the last report


def test_a_replay_refuses_a_move_the_recording_did_not_make() -> None:
    """A free move where the recording sent a command is stopped with a clear error."""
    from rex_bt.interface import TimedMotion

    scenario = load_scenario(ROOT / "worlds" / "paper_example.yaml")
    _, transcript = _record(scenario, RunConfig(strategy="volume", rules="paper1985"))
    with pytest.raises(ReplayError, match="asked move primary; the recording has send"):
        ReplayGround(transcript).move(TimedMotion("primary", 1.0, (0.0,), ((0.0,),)))


def test_a_run_of_other_rules_on_a_recording_halts_and_never_hangs() -> None:
    """Other rules on a recording: the run halts, saying where it departed; it never hangs."""
    scenario = load_scenario(ROOT / "worlds" / "paper_example.yaml")
    _, transcript = _record(scenario, RunConfig(strategy="volume", rules="paper1985"))
    result = _replay(scenario, RunConfig(strategy="volume", rules="keyhole"), transcript)
    assert result.outcome == "halted"
    assert "overdue" in result.reason or "ReplayError" in result.reason


def test_a_replay_moves_the_truck_where_the_recording_did() -> None:
    """A movable truck 9 m off: the move is a message, recorded and played back alike."""
    paper = (ROOT / "worlds" / "paper_example.yaml").read_text()
    scenario = load_scenario_text(paper.replace(
        "truck: {x: -0.9 m, y: 2.5, yaw: 0 deg}",
        "truck: {x: -9 m, y: 2.5, yaw: 0 deg, movable: true, "
        "region: {x: [-1.5 m, -0.8 m], y: [1.5, 3.5]}}", 1), "far_movable.yaml")
    config = RunConfig(seed=3)
    recorded, transcript = _record(scenario, config)
    assert [e.what for e in transcript.exchanges if e.kind == "send"].count("truck") == 1
    replayed = _replay(scenario, config, transcript)
    assert recorded.outcome == "exposed" and format_listing(replayed) == format_listing(recorded)
    assert (replayed.stats.passed, replayed.stats.sim_time_s) == (
        recorded.stats.passed, recorded.stats.sim_time_s)
