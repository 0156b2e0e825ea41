"""Issue 28's properties over random realistic worlds (`rex new-world --ground realistic`).

Bounded for two shared cores (about a second a run): small example counts, derandomized so
the file runs the same examples each time; the campaign's 5 ft sites and 4 ft ones.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from typing import Any

import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from rex_bt.behaviours.context import RunContext
from rex_bt.record.events import Event
from rex_bt.record.results import RunResult
from rex_bt.run.config import RunConfig
from rex_bt.run.runner import run_scenario
from rex_bt.world.scenario import load_scenario_text
from rex_bt.world.worldgen import generate_world_text

TRULY_PCT = 95.0
SITE_FT = (4.0, 4.0, 4.0)
RULES = ("paper1985", "improved", "modern_18in", "keyhole")
OUTCOMES = ("exposed", "not_found", "unreachable", "ambiguous", "struck")


@dataclass
class Recorder:
    """Every event of a run, and the close views the model held at its end."""

    events: list[tuple[str, dict[str, Any]]] = field(default_factory=list)
    seen: dict[str, Any] = field(default_factory=dict)

    def __call__(self, event: Event) -> None:
        """Take one event."""
        self.events.append((event.kind, event.data))

    def tick(self, ctx: RunContext) -> None:
        """After each tick: the close views the world model keeps."""
        self.seen = {n: o.seen for n, o in ctx.model.objects.items() if o.seen is not None}


def _run(world_seed: int, rules: str, seed: int, obstructions: int = 2,
         site_ft: tuple[float, float, float] = SITE_FT) -> tuple[RunResult, Recorder]:
    text = generate_world_text(world_seed, obstructions, site_ft, "realistic")
    rec = Recorder()
    result = run_scenario(load_scenario_text(text, f"random_{world_seed}.yaml"),
                          RunConfig(strategy="volume", rules=rules, seed=seed),
                          listeners=[rec], on_tick=rec.tick)
    return result, rec


def _commands_after_first_strike(rec: Recorder) -> list[dict[str, Any]]:
    first = next((k for k, (kind, d) in enumerate(rec.events)
                  if kind == "report" and (d.get("strikes") or 0) > 0), None)
    if first is None:
        return []
    return [d for kind, d in rec.events[first + 1:] if kind == "command"]


@settings(max_examples=40, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])
@given(world_seed=st.integers(0, 10_000), rules=st.sampled_from(RULES),
       small=st.booleans())
def test_exposed_implies_the_target_is_truly_bare(world_seed: int, rules: str,
                                                  small: bool) -> None:
    """Any random realistic world and rulebook: `exposed` only with >= 95 % of the target bare."""
    result, _ = _run(world_seed, rules, world_seed, site_ft=SITE_FT if small else (5.0, 5.0, 5.0))
    s = result.stats
    assert result.outcome in OUTCOMES, result.reason
    assert s.true_exposed == (s.target_exposed_pct >= TRULY_PCT)
    if result.outcome == "exposed":
        assert s.target_exposed_pct >= TRULY_PCT, result.reason
        evidence = result.exposure_evidence
        assert evidence is not None and evidence["matches"], evidence


@settings(max_examples=15, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])
@example(world_seed=4, seed=3, rules="paper1985", obstructions=2, issue=True)  # its run
@example(world_seed=14, seed=14, rules="paper1985", obstructions=4, issue=False)  # strikes
@example(world_seed=21, seed=21, rules="improved", obstructions=4, issue=False)
@given(world_seed=st.integers(0, 10_000), seed=st.integers(0, 100),
       rules=st.sampled_from(("paper1985", "improved")), obstructions=st.integers(3, 4),
       issue=st.just(False))
def test_no_run_digs_on_after_a_strike(world_seed: int, seed: int, rules: str,
                                       obstructions: int, issue: bool) -> None:
    """A run with a strike ends `struck` after exactly one strike pass, with no command after."""
    result, rec = _run(world_seed, rules, seed, obstructions, (5.0, 5.0, 5.0))
    s = result.stats
    assert _commands_after_first_strike(rec) == []
    if s.strikes or result.outcome == "struck":
        assert (result.outcome, s.strikes) == ("struck", 1), result.reason
        assert result.strike is not None and result.strike.true_object is not None
        assert result.as_json()["strike"]["command"] == result.strike.command
    if issue:  # the issue's world_00004 at seed 3: 10 strikes on main 4752e2a
        assert result.outcome == "struck"


@settings(max_examples=4, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])
@given(world_seed=st.integers(0, 10_000), rules=st.sampled_from(("improved", "keyhole")))
def test_the_same_seed_gives_the_same_observations_and_bytes(world_seed: int, rules: str) -> None:
    """Two runs of one random realistic world and seed: the same close views, evidence and JSON."""
    first, rec_a = _run(world_seed, rules, world_seed + 1)
    again, rec_b = _run(world_seed, rules, world_seed + 1)
    assert rec_a.seen == rec_b.seen
    assert first.exposure_evidence == again.exposure_evidence
    a = json.dumps(first.as_json(), indent=2, sort_keys=True).encode()
    b = json.dumps(again.as_json(), indent=2, sort_keys=True).encode()
    assert a == b


@pytest.mark.parametrize("world_seed", range(11, 51))
def test_ideal_ground_keyhole_still_truly_exposes(world_seed: int) -> None:
    """Ideal random worlds (`--random 40 --seed 11`, volume): keyhole exposes, truly."""
    text = generate_world_text(world_seed, 2)
    result = run_scenario(load_scenario_text(text, f"random_{world_seed}.yaml"),
                          RunConfig(strategy="volume", rules="keyhole", seed=11))
    assert result.outcome == "exposed", result.reason
    assert result.stats.target_exposed_pct >= TRULY_PCT
    assert result.stats.strikes == 0


@pytest.mark.parametrize("rules", ("paper1985", "improved", "keyhole"))
def test_the_seed_21_campaigns_false_claim_world_37(rules: str) -> None:
    """`--random 100 --seed 21 --ground realistic`'s world 37: no rulebook claims falsely.

    An unmapped 6 in steel twin lies 15 in from where the map draws the 6 in main (the main is
    34 in off); radar saw the true main, never uncovered. improved and keyhole called the twin
    the target (the campaign's only false claims on 7a92b80).
    """
    text = generate_world_text(37, 2, (5.0, 5.0, 5.0), "realistic")
    result = run_scenario(load_scenario_text(text, "world_00037.yaml"),
                          RunConfig(strategy="volume", rules=rules, seed=21))
    assert result.outcome in OUTCOMES, result.reason
    if result.outcome == "exposed":
        assert result.stats.target_exposed_pct >= TRULY_PCT, result.exposure_evidence
