"""Issue 28's hard worlds: what a run claims against what the ground says it uncovered.

Each world is run in-process under the rulebooks its claim names, for a few seeds; every test
checks the truth (`target_exposed_pct`, strikes) beside the outcome.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import pytest

from rex_bt.behaviours.context import RunContext
from rex_bt.cli import main
from rex_bt.record.events import Event
from rex_bt.record.results import RunResult
from rex_bt.report.listing import format_outcome
from rex_bt.run.config import RunConfig
from rex_bt.run.runner import run_world
from rex_bt.sim.realistic import detection_probability
from rex_bt.sim.sensors import range_m
from rex_bt.sim.soil import SoilGrid
from rex_bt.world.scenario import DEFAULT_SENSORS, load_scenario

WORLDS = Path(__file__).resolve().parent.parent / "worlds"
RULEBOOKS = ("paper1985", "improved", "modern_18in", "keyhole")
SEEDS = (0, 1, 2)
TRULY_PCT = 95.0  # the truth's share of the exposure shell that counts as exposed
SENSOR_KINDS = frozenset(DEFAULT_SENSORS)
RUN_OUTCOMES = ("exposed", "not_found", "unreachable", "ambiguous", "struck")


@dataclass
class Recorder:
    """Every event of a run, in order."""

    events: list[Event] = field(default_factory=list)

    def __call__(self, event: Event) -> None:
        """Take one event."""
        self.events.append(event)


def _run(world: str, rules: str, seed: int) -> tuple[RunResult, Recorder]:
    rec = Recorder()
    result = run_world(WORLDS / world, RunConfig(rules=rules, seed=seed), listeners=[rec])
    return result, rec


def _no_false_claim(result: RunResult) -> None:
    """The one promise of every run: `exposed` only when the ground says the target is bare."""
    s = result.stats
    assert result.outcome in RUN_OUTCOMES, result.reason
    assert s.true_exposed == (s.target_exposed_pct >= TRULY_PCT)
    if result.outcome == "exposed":
        assert s.target_exposed_pct >= TRULY_PCT, (
            f"claimed exposed with {s.target_exposed_pct:.1f} % of {result.world}'s target "
            f"bare: {result.reason}; evidence {result.exposure_evidence}")


def _cli(capsys: pytest.CaptureFixture[str]) -> Callable[..., tuple[int, str]]:
    def call(*argv: str) -> tuple[int, str]:
        status = main(list(argv))
        return status, capsys.readouterr().out
    return call


# -- a. a decoy of another diameter where the map draws the target -----------------------------

def test_the_decoy_lies_where_the_map_draws_the_main() -> None:
    """decoy_at_drawn_line: the 2 in service lies inside the main's drawn envelope, the main not."""
    scenario = load_scenario(WORLDS / "decoy_at_drawn_line.yaml")
    drawn = next(r for r in scenario.utility_map.records if r.name == "gas_main")
    main_, service = (next(o for o in scenario.objects if o.name == n)
                      for n in ("gas_main", "steel_service"))
    assert scenario.physics.sensing == "realistic"
    assert service.bounds.overlaps(drawn.bounds.inflated(drawn.uncertainty_m))
    assert not main_.bounds.overlaps(drawn.bounds.inflated(drawn.uncertainty_m))
    assert not any(r.name == "steel_service" for r in scenario.utility_map.records)


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("rules", RULEBOOKS)
def test_no_rulebook_calls_the_decoy_the_main(rules: str, seed: int) -> None:
    """Every shipped rulebook: `exposed` on the decoy world only with >= 95 % of the main bare."""
    result, _ = _run("decoy_at_drawn_line.yaml", rules, seed)
    _no_false_claim(result)


@pytest.mark.parametrize("seed", SEEDS)
def test_keyhole_finds_and_truly_exposes_the_main_past_the_decoy(seed: int) -> None:
    """Keyhole on the decoy world rules the service out, searches on and truly exposes the main."""
    result, _ = _run("decoy_at_drawn_line.yaml", "keyhole", seed)
    assert result.stats.strikes == 0
    assert result.stats.target_exposed_pct >= TRULY_PCT, (result.outcome, result.reason)
    assert result.outcome == "exposed", result.reason
    evidence = result.exposure_evidence
    assert evidence is not None and evidence["matches"] and "6" in evidence["seen"]


# -- b. identical twin lines -------------------------------------------------------------------

def test_both_twins_lie_inside_the_targets_map_band() -> None:
    """twin_lines: two identical unmapped-and-mapped lines, both inside the drawn band."""
    scenario = load_scenario(WORLDS / "twin_lines.yaml")
    drawn = next(r for r in scenario.utility_map.records if r.name == "gas_main")
    band = drawn.bounds.inflated(drawn.uncertainty_m)
    main_, twin = (next(o for o in scenario.objects if o.name == n)
                   for n in ("gas_main", "twin_main"))
    assert main_.material == twin.material
    assert main_.bounds.size == pytest.approx(twin.bounds.size)
    assert main_.bounds.overlaps(band) and twin.bounds.overlaps(band)
    assert [r.name for r in scenario.utility_map.records] == ["gas_main"]


@pytest.mark.parametrize("seed", (0, 1, 2, 3))
def test_twin_lines_end_ambiguous_naming_both_or_truly_exposed(seed: int) -> None:
    """Keyhole on twin lines: `ambiguous` naming two candidates, or the right line truly bare."""
    result, _ = _run("twin_lines.yaml", "keyhole", seed)
    _no_false_claim(result)
    assert result.stats.strikes == 0
    assert result.outcome in ("ambiguous", "exposed"), result.reason
    if result.outcome == "ambiguous":
        assert "a person must decide" in result.reason
        assert "gas_main and " in result.reason  # the believed target and its rival by name


def test_an_ambiguous_run_exits_1(capsys: pytest.CaptureFixture[str]) -> None:
    """`rex run` of twin lines (seed 1, ambiguous on 7a92b80): ambiguous says so and exits 1."""
    status, out = _cli(capsys)("run", str(WORLDS / "twin_lines.yaml"), "--rules", "keyhole",
                               "--seed", "1")
    outcome = next(line for line in out.splitlines() if line.startswith("outcome: "))
    assert outcome.startswith(("outcome: ambiguous", "outcome: exposed")), outcome
    if outcome.startswith("outcome: ambiguous"):
        assert "a person must decide" in out
        assert status == 1
    else:
        assert status == 0 and "truly exposed       yes" in out


# -- c. a plastic target no scan can see -------------------------------------------------------

def test_the_plastic_main_is_off_its_map_in_radar_blind_clay() -> None:
    """plastic_unseen_by_radar: radar sees it under 2 % from 18 in above; drawn off its band."""
    scenario = load_scenario(WORLDS / "plastic_unseen_by_radar.yaml")
    main_ = scenario.target
    assert main_.material == "plastic" and scenario.physics.radar_attenuation_db_per_m >= 30
    assert scenario.physics.sensing == "realistic"
    radar = DEFAULT_SENSORS["radar"]
    near = range_m(main_.bounds, main_.bounds.hi[2] + 0.4572)
    assert detection_probability(radar, "plastic", 0.1016, near, scenario.physics) < 0.02
    drawn = next(r for r in scenario.utility_map.records if r.name == main_.name)
    off = max(abs(a - b) for a, b in zip(drawn.bounds.center, main_.bounds.center, strict=True))
    assert off > drawn.uncertainty_m


@pytest.mark.parametrize("seed", SEEDS)
def test_keyhole_finds_the_plastic_main_by_trial_slits(seed: int) -> None:
    """No scan reports the plastic main; keyhole potholes across its line and truly exposes it."""
    scenario = load_scenario(WORLDS / "plastic_unseen_by_radar.yaml")
    truth = scenario.target.bounds
    sensed: set[str] = set()

    def watch(ctx: RunContext) -> None:
        sensed.update(o.source for o in ctx.model.objects.values()
                      if o.source in SENSOR_KINDS and o.bounds.overlaps(truth))

    result = run_world(WORLDS / "plastic_unseen_by_radar.yaml",
                       RunConfig(rules="keyhole", seed=seed), on_tick=watch)
    assert sensed == set(), f"a scan reported the main ({sensed}): the world is not hard"
    rules = [s.rule for s in result.steps]
    assert any(r.startswith("fallback::scan_pothole") for r in rules), rules
    assert result.stats.strikes == 0
    assert result.stats.target_exposed_pct >= TRULY_PCT, (result.outcome, result.reason)
    assert result.outcome == "exposed", result.reason


# -- d. a strike on what no scan saw -----------------------------------------------------------

def test_the_strike_world_bar_is_unseen_and_in_the_augers_path() -> None:
    """strike_unseen_bar: the bar is unmapped, fills soil cells, too thin to see from the top."""
    scenario = load_scenario(WORLDS / "strike_unseen_bar.yaml")
    bar = next(o for o in scenario.objects if o.name == "tie_bar")
    assert not bar.preplanned and bar.material == "steel"
    mag = DEFAULT_SENSORS["magnetometer"]
    assert mag.min_size_at_1m_m * (0.1 - bar.bounds.hi[2]) > 0.0127  # its width is below that
    soil = SoilGrid(scenario.site.bounds, scenario.soil_resolution_m, scenario.objects)
    assert int((soil.object_id == 1 + scenario.objects.index(bar)).sum()) > 0


def test_a_strike_ends_the_run_struck_with_nothing_dug_after() -> None:
    """paper1985 on strike_unseen_bar: one strike, outcome `struck`, no command after the strike."""
    result, rec = _run("strike_unseen_bar.yaml", "paper1985", 0)
    assert result.outcome == "struck", result.reason
    assert result.stats.strikes == 1
    assert result.stats.strikes_undetected == 1
    kinds = [(e.kind, e.data) for e in rec.events]
    first = next(k for k, (kind, d) in enumerate(kinds)
                 if kind == "report" and (d.get("strikes") or 0) > 0)
    after = [d for kind, d in kinds[first + 1:] if kind == "command"]
    assert after == [], f"commands sent after the first strike: {after}"
    assert kinds[-1][0] == "outcome" and kinds[-1][1]["outcome"] == "struck"


def test_the_strike_names_the_command_and_the_truth() -> None:
    """The JSON `strike` names the striking primary command, its rule, and the true object."""
    result, _ = _run("strike_unseen_bar.yaml", "paper1985", 0)
    doc = json.loads(json.dumps(result.as_json()))
    strike = doc["strike"]
    assert "primary" in strike["command"] and "prim_ex_plan::top_slice" in strike["command"]
    assert strike["true_object"] == "tie_bar"
    assert strike["at_s"] > 0.0
    assert {"min_x", "max_x", "min_z", "max_z"} <= set(strike["contact"])
    assert "struck:" in format_outcome(result)


def test_the_strike_says_nothing_was_believed_where_no_scan_saw_the_bar() -> None:
    """What was believed at the strike is the model before the strike: nothing, for an unseen bar.

    The bar entered the world model only from the striking command's own report; calling that
    object "believed there" would say the supervisor knew of it and dug into it anyway.
    """
    result, rec = _run("strike_unseen_bar.yaml", "paper1985", 0)
    before = set()
    for e in rec.events:
        if e.kind == "report" and (e.data.get("strikes") or 0) > 0:
            break
        if e.kind == "world_model" and e.data.get("change") == "object_added":
            before.add(e.data["name"])
    assert result.strike is not None
    assert result.strike.believed in (before | {"nothing known"}), (
        f"strike.believed {result.strike.believed!r} was not in the model before the strike "
        f"(known then: {sorted(before)})")
    assert result.strike.believed == "nothing known"
    assert result.strike.believed_bounds is None
    assert "nothing was believed there" in result.reason


def test_a_struck_run_exits_1(capsys: pytest.CaptureFixture[str]) -> None:
    """`rex run` of the strike world prints `struck` and a `struck:` line, and exits 1."""
    status, out = _cli(capsys)("run", str(WORLDS / "strike_unseen_bar.yaml"))
    assert "outcome: struck" in out and "\nstruck: by the primary command" in out
    assert status == 1


@pytest.mark.parametrize("rules", RULEBOOKS)
def test_no_rulebook_digs_on_after_striking_the_bar(rules: str) -> None:
    """Every shipped rulebook on strike_unseen_bar: a strike ends the run `struck`, one strike."""
    result, rec = _run("strike_unseen_bar.yaml", rules, 0)
    _no_false_claim(result)
    if result.stats.strikes or result.outcome == "struck":
        assert (result.outcome, result.stats.strikes) == ("struck", 1), result.reason
    first = next((k for k, e in enumerate(rec.events)
                  if e.kind == "report" and (e.data.get("strikes") or 0) > 0), None)
    if first is not None:
        assert not any(e.kind == "command" for e in rec.events[first + 1:])
