"""Whole runs: the paper's example under each strategy, and the other shipped worlds."""

from __future__ import annotations

from functools import cache
from pathlib import Path

import pytest
from knowledge_fixtures import PAPER_STEPS

from rex_bt.knowledge.rulebook import load_rulebook
from rex_bt.record.results import RunResult
from rex_bt.run.config import STRATEGY_NAMES, RunConfig
from rex_bt.run.runner import run_world

WORLDS = Path(__file__).resolve().parent.parent / "worlds"
PAPER_ORDER = [("start", "site"), ("preplan", "site"), *PAPER_STEPS, ("stop", "site")]


@cache
def paper(strategy: str) -> RunResult:
    """The paper's example, run once per strategy for the whole module."""
    return run_world(WORLDS / "paper_example.yaml", RunConfig(strategy=strategy))


@pytest.mark.parametrize("strategy", STRATEGY_NAMES)
def test_paper_example_exposes_the_target_in_the_papers_13_steps(strategy: str) -> None:
    """Each strategy: exposed, no strike, the whole target shell cleared, the paper's order.

    The primary comes closest over the obstruction, where rule 5 stops it 2 in above.
    """
    result = paper(strategy)
    assert result.outcome == "exposed", result.reason
    assert result.stats.strikes == 0
    assert result.stats.target_exposed_pct == pytest.approx(100.0)
    assert [(s.activity, s.region) for s in result.steps] == PAPER_ORDER
    clearance_m = result.stats.min_clearance_m
    assert clearance_m is not None and clearance_m >= load_rulebook().middle.clearance_m


def test_strategies_differ_only_in_the_supervisors_work() -> None:
    """Figure 3-1's claims: clips and passed fall element > sequence > volume; the dig is equal."""
    el, seq, vol = (paper(s).stats for s in ("element", "sequence", "volume"))
    assert el.clips > seq.clips > vol.clips
    assert el.passed > seq.passed > vol.passed
    for stats in (el, seq):
        assert stats.excavated_pct == pytest.approx(vol.excavated_pct, abs=1e-6)
        assert stats.primary_pct == pytest.approx(vol.primary_pct, abs=1e-6)
    assert min(el.extensions, seq.extensions, vol.extensions) >= 1


def test_the_two_models_agree_at_the_end() -> None:
    """Every exposed object is in the world model within a cell of the truth (paper 2.4.3)."""
    stats = paper("volume").stats
    assert stats.model_disagreement_m is not None
    assert stats.model_disagreement_m <= 0.0254 + 1e-9


def test_the_obstruction_is_found_by_the_first_scan() -> None:
    """The unmapped water line enters the world model at the first scan, not before."""
    seen: list[str] = []  # "step" for each listing step, else the name of an added object

    def listen(event):  # type: ignore[no-untyped-def]
        if event.kind == "step":
            seen.append("step")
        if event.kind == "world_model" and event.data["change"] == "object_added":
            seen.append(event.data["name"])

    run_world(WORLDS / "paper_example.yaml", RunConfig(strategy="volume"), listeners=[listen])
    names = seen
    first_found = names.index("found_1")
    assert names[:first_found].count("step") == 3  # start, preplan, scan


def test_too_deep_target_is_not_found_after_the_fallback_sequence() -> None:
    """Scan, scan again, top slice, scan, the closer scan, stop not_found; nothing struck."""
    result = run_world(WORLDS / "too_deep.yaml")
    assert result.outcome == "not_found"
    assert [s.activity for s in result.steps] == [
        "start", "preplan", "scan", "scan", "primary", "scan", "scan", "stop"]
    assert result.steps[-2].rule == "fallback::scan_closer"
    assert result.stats.strikes == 0


@pytest.mark.parametrize("world", ["rex_field.yaml", "target_along_y.yaml",
                                   "plastic_target.yaml", "rock_over_target.yaml"])
def test_other_shipped_worlds_end_sensibly_without_a_strike(world: str) -> None:
    """Exposed, or unreachable with a reason; never a strike."""
    result = run_world(WORLDS / world)
    assert result.outcome in ("exposed", "unreachable"), result.reason
    if result.outcome == "unreachable":
        assert result.reason
    assert result.stats.strikes == 0


def test_a_strike_event_names_the_object_struck() -> None:
    """The strike world's events hold one `strike` naming the true tie bar and the command."""
    from rex_bt.record.event_kinds import StrikeEvent
    from rex_bt.record.events import Event

    seen: list[Event] = []
    result = run_world(WORLDS / "strike_unseen_bar.yaml", RunConfig(), listeners=(seen.append,))
    strikes = [e.payload for e in seen if isinstance(e.payload, StrikeEvent)]
    assert result.outcome == "struck" and len(strikes) == 1
    assert strikes[0].true_object == "tie_bar" and strikes[0].believed == "nothing known"
    assert result.strike is not None and strikes[0].command == result.strike.command
