"""The strike risk the supervisor believes (issue 29): what no scan reported, where it digs."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rex_bt.errors import RulebookError
from rex_bt.knowledge.risk import PRIOR_KINDS, StrikeRisk, chance
from rex_bt.knowledge.rulebook import load_rulebook, parse_rulebook
from rex_bt.record.results import RunResult
from rex_bt.run.config import RunConfig
from rex_bt.run.runner import run_scenario
from rex_bt.safety.faults import with_faults
from rex_bt.world.geometry import Cuboid
from rex_bt.world.scenario import DEFAULT_SENSORS, load_scenario
from rex_bt.world.scenario_types import SensorSpec
from rex_bt.world_model.looks import Look

SITE = Cuboid((0.0, 0.0, -1.524), (1.524, 1.524, 0.0))
SENSORS = tuple(DEFAULT_SENSORS.values())
ALL = ("magnetometer", "radar", "sonar")
TRENCH = Cuboid((0.0, 0.6, -0.6), (1.524, 0.9, -0.3))  # an auger layer along x


def _risk(attenuation: float = 8.0, may_miss: bool = True, density: float = 0.3) -> StrikeRisk:
    return StrikeRisk(SITE, SENSORS, may_miss, attenuation, density)


def _surface_look(z_m: float = 0.1) -> Look:
    return Look(Cuboid(SITE.lo, (SITE.hi[0], SITE.hi[1], 0.0)), z_m, ALL)


def test_an_ideal_scanner_that_looked_everywhere_leaves_no_risk() -> None:
    """Ideal sensors see every line within range: a trench in range carries no risk."""
    assert _risk(may_miss=False).command_rate(TRENCH, [], [], [_surface_look()]) == 0.0


def test_no_scan_at_all_leaves_the_whole_prior() -> None:
    """Unscanned, every line crossing the trench is unreported: the rate is the prior's."""
    rate = _risk().command_rate(TRENCH, [], [], [])
    assert rate > 0.0
    assert _risk(density=0.6).command_rate(TRENCH, [], [], []) == pytest.approx(2 * rate)


def test_space_already_dug_reveals_what_ran_through_it() -> None:
    """A trench layer inside an air-knife slit of the same place carries no risk."""
    slit = TRENCH.inflated(0.3)
    assert _risk().command_rate(TRENCH, [], [slit], [_surface_look()]) == 0.0


def test_a_run_that_sent_no_destructive_command_has_no_risk() -> None:
    """The air knife alone charges nothing: the ledger's chance stays 0."""
    risk = _risk()
    assert (risk.rate, risk.probability, risk.largest()) == (0.0, 0.0, [])


def test_the_ledger_charges_each_place_once() -> None:
    """A second command over the same volume adds nothing: a line there was struck first."""
    risk = _risk()
    first = risk.charge("a", TRENCH, [], [], [_surface_look()])
    assert first > 0.0 and risk.charge("b", TRENCH, [], [], [_surface_look()]) == 0.0
    assert [c.command for c in risk.largest()] == ["a"]


@settings(max_examples=25, deadline=None)
@given(st.floats(0.0, 40.0), st.floats(0.0, 20.0), st.floats(0.0, 0.5))
def test_more_attenuation_never_lowers_the_risk(base: float, more: float, z_m: float) -> None:
    """Wetter soil (more radar loss) never makes a trench safer."""
    look = [_surface_look(z_m)]
    low = _risk(base).command_rate(TRENCH, [], [], look)
    assert _risk(base + more).command_rate(TRENCH, [], [], look) >= low - 1e-12


@settings(max_examples=25, deadline=None)
@given(st.floats(0.05, 0.5), st.floats(-0.5, -0.05))
def test_less_scanning_never_lowers_the_risk(z_surface: float, z_floor: float) -> None:
    """Dropping a look (here the closer one from a trench floor) never lowers the risk."""
    looks = [_surface_look(z_surface), Look(TRENCH, z_floor, ("radar",))]
    both = _risk().command_rate(TRENCH, [], [], looks)
    assert _risk().command_rate(TRENCH, [], [], looks[:1]) >= both - 1e-12


@pytest.mark.parametrize(("key", "value", "expected"), [
    ("max_strike_probability", ".nan", "risk.max_strike_probability"),
    ("max_strike_probability", "0", "a finite number above 0 and at most 1"),
    ("max_strike_probability", "1.5", "a finite number above 0 and at most 1"),
    ("unmapped_lines_per_m2", "-0.1", "a finite number from 0 to 100 per m2"),
    ("unmapped_lines_per_m2", ".inf", "risk.unmapped_lines_per_m2"),
])
def test_a_bad_budget_or_prior_is_refused_in_one_line(key: str, value: str,
                                                      expected: str) -> None:
    """A budget not in (0, 1] or a prior density negative or not finite: one clear error."""
    import importlib.resources

    text = importlib.resources.files("rex_bt.knowledge").joinpath("improved.yaml").read_text()
    text += f"risk:\n  {key}: {value}\n"
    with pytest.raises(RulebookError) as err:
        parse_rulebook(text, "bad.yaml")
    assert expected in str(err.value) and "\n" not in str(err.value)


def test_the_shipped_rulebooks_state_the_prior() -> None:
    """Every shipped rulebook has the prior's default, 0.6 lines per m2 not where believed."""
    for name in ("paper1985", "improved", "keyhole", "modern_18in"):
        assert load_rulebook(name).risk.lines_per_m2 == pytest.approx(0.6)


PARALLEL = Path(__file__).resolve().parents[1] / "worlds" / "parallel_plastic_wet_clay.yaml"


def _run_parallel(seed: int, *faults: str) -> RunResult:
    scenario = with_faults(load_scenario(PARALLEL), faults)
    return run_scenario(scenario, RunConfig(rules=load_rulebook("keyhole"), seed=seed,
                                            strategy="volume"))


def test_the_same_seed_gives_the_same_risk() -> None:
    """Two runs of one world and seed predict the same risk, contributor by contributor."""
    first, again = _run_parallel(2), _run_parallel(2)
    assert first.stats.predicted_strike_risk > 0.0
    assert (first.stats.predicted_strike_risk, first.strike_risk) == (
        again.stats.predicted_strike_risk, again.strike_risk)


def test_a_run_only_the_air_knife_dug_has_no_risk() -> None:
    """The auger failed at 0 s, the air knife dug it all: the run's predicted risk is 0."""
    run = _run_parallel(2, "primary_fault@0s")
    assert run.stats.excavated_pct > 0.0 and run.stats.primary_pct == 0.0
    assert run.stats.predicted_strike_risk == 0.0 and run.strike_risk is not None
    assert run.strike_risk["largest"] == []


@pytest.mark.parametrize(("key", "value"), [
    ("max_strike_probability", "-0.5"), ("unmapped_lines_per_m2", ".nan")])
def test_the_cli_refuses_a_bad_budget_or_prior_with_status_2(
        tmp_path: Path, capsys: pytest.CaptureFixture[str], key: str, value: str) -> None:
    """`rex run --rules` with a bad risk value: one line naming the field, exit 2."""
    import importlib.resources

    from rex_bt.cli import main

    text = importlib.resources.files("rex_bt.knowledge").joinpath("improved.yaml").read_text()
    bad = tmp_path / "bad.yaml"
    bad.write_text(text + f"risk:\n  {key}: {value}\n")
    assert main(["run", "--rules", str(bad)]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1 and f"risk.{key}" in err, err


def test_a_chance_is_never_negative_zero() -> None:
    """No rate gives -0.0 (it printed as '-0.0' in the campaign CSV), the ledger's neither."""
    assert str(chance(0.0)) == "0.0" and chance(-1e-18) == 0.0
    assert chance(1.0) == pytest.approx(0.6321205588)
    assert str(_risk().probability) == "0.0"


def test_the_data_sheet_is_read_once_per_sensor_height_and_kind(
        monkeypatch: pytest.MonkeyPatch) -> None:
    """A run's later commands seen from the same heights read no new detection chances."""
    import rex_bt.knowledge.risk as risk_module

    calls: list[float] = []
    real = risk_module.detection_probability

    def counted(*args: object) -> float:
        calls.append(1.0)
        return real(*args)  # type: ignore[arg-type]

    monkeypatch.setattr(risk_module, "detection_probability", counted)
    risk = _risk(attenuation=7.654321)  # a loss no other test uses: nothing read before
    first = risk.command_rate(TRENCH, [], [], [_surface_look()])
    read = len(calls)
    other = Cuboid((0.3, 0.0, -0.6), (0.6, 1.524, -0.3))  # another place, the same looks
    assert read > 0 and first > 0.0 and risk.command_rate(other, [], [], [_surface_look()]) > 0.0
    assert len(calls) == read


def _box_by_box(c: np.ndarray, z: np.ndarray, half: float, volume: Cuboid,
                claimed: list[Cuboid], across: int) -> np.ndarray:
    """The places a line crosses `volume` and no claimed box, testing one box after another."""
    cc, zz = np.meshgrid(c, z, indexing="ij")

    def over(b: Cuboid) -> np.ndarray:
        return ((cc + half > b.lo[across]) & (cc - half < b.hi[across])
                & (zz + half > b.lo[2]) & (zz - half < b.hi[2]))

    hit = over(volume)
    for b in claimed:
        hit &= ~over(b)
    return hit


CORNER = st.tuples(st.floats(0.0, 1.5), st.floats(0.0, 1.5), st.floats(-1.5, 0.0))


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(CORNER, CORNER), min_size=0, max_size=30), st.integers(0, 1),
       st.sampled_from([0.0254, 0.0508, 0.1016]))
def test_claimed_boxes_at_once_are_box_after_box(
        corners: list[tuple[tuple[float, float, float], tuple[float, float, float]]],
        across: int, half: float) -> None:
    """All claimed boxes tested at once leave exactly the places testing them one by one does."""
    from rex_bt.knowledge.risk import _unclaimed

    boxes = [Cuboid(tuple(map(min, a, b)), tuple(map(max, a, b)))  # type: ignore[arg-type]
             for a, b in corners]
    c = np.arange(0.0127, 1.524, 0.0254)
    z = np.arange(-1.524 + 0.0127, -0.1524, 0.0254)
    lo = np.array([b.lo for b in boxes], dtype=float).reshape(-1, 3)
    hi = np.array([b.hi for b in boxes], dtype=float).reshape(-1, 3)
    want = _box_by_box(c, z, half, TRENCH, boxes, across)
    got = _unclaimed(c, z, half, TRENCH, lo, hi, across)
    assert (got if got is not None else np.zeros_like(want)).tolist() == want.tolist()


TOP_SLICE = Cuboid((0.0, 0.0, -0.9), (1.524, 1.524, 0.0))  # the whole footprint, 35 in deep


def test_a_volume_chosen_where_nothing_was_reported_holds_a_missed_line_likelier(
        monkeypatch: pytest.MonkeyPatch) -> None:
    """A top slice over the scanned footprint is charged 1.5x more; a slit within 15 %.

    Most of a line's places lie in the slice and the scans would have reported most of those:
    that nothing was reported there makes it likelier a line in it was missed.
    """
    import rex_bt.knowledge.risk as risk_module

    look = [_surface_look()]
    selected = _risk().command_rate(TOP_SLICE, [], [], look)
    monkeypatch.setattr(risk_module, "selected", lambda missed, reported: missed)
    independent = _risk().command_rate(TOP_SLICE, [], [], look)
    assert selected > 1.5 * independent > 0.0
    thin = Cuboid((0.0, 0.7, -0.3), (1.524, 0.8, 0.0))  # a slit: few of any line's places
    monkeypatch.undo()
    near = _risk().command_rate(thin, [], [], look)
    monkeypatch.setattr(risk_module, "selected", lambda missed, reported: missed)
    assert near == pytest.approx(_risk().command_rate(thin, [], [], look), rel=0.15)


@settings(max_examples=60, deadline=None)
@given(st.floats(0.0, 1.0), st.floats(0.0, 1.0), st.floats(0.0, 1.0), st.floats(0.0, 1.0))
def test_the_selection_never_lowers_a_chance_and_grows_with_what_is_missed(
        a: float, b: float, more_missed: float, less_reported: float) -> None:
    """selected(m, r) >= m, at most 1, 0 for nothing missed; grows with m and with r."""
    from rex_bt.knowledge.risk import selected

    missed, reported = a * (1 - b), b * (1 - a) * 0.999  # a line's shares: m + r <= 1
    s = selected(missed, reported)
    assert missed - 1e-12 <= s <= 1.0 and selected(0.0, reported) == 0.0
    assert selected(missed + more_missed * (1 - missed - reported), reported) >= s - 1e-12
    assert selected(missed, reported * (1 - less_reported)) <= s + 1e-12


def _grid_missed(risk: StrikeRisk, c: np.ndarray, z: np.ndarray, across: int, half: float,
                 material: str, section: float, looks: list[Look]) -> np.ndarray:
    """The chance every scan missed, place by place over the whole grid, key after key."""
    from rex_bt.knowledge.risk import _detection_row

    cc, _ = np.meshgrid(c, z, indexing="ij")
    covered: dict[tuple[str, float], np.ndarray] = {}
    for look in looks:
        under = (cc >= look.footprint.lo[across]) & (cc <= look.footprint.hi[across])
        for kind in look.sensors:
            key = (kind, round(look.sensor_z_m, 3))
            covered[key] = covered[key] | under if key in covered else under
    miss = np.ones_like(cc)
    specs: dict[str, SensorSpec] = {s.kind: s for s in risk.sensors}
    for (kind, z_m), under in sorted(covered.items()):
        spec = specs.get(kind)
        if spec is None or not under.any():
            continue
        ranges = np.maximum(z_m - (z + half), 0.05)
        row = _detection_row(spec, material, section, tuple(ranges.tolist()),
                             risk.attenuation_db_per_m, risk.may_miss)
        miss = np.where(under, miss * (1.0 - np.broadcast_to(row, cc.shape)), miss)
    return miss


LOOK = st.tuples(st.floats(0.0, 1.5), st.floats(0.0, 1.5), st.floats(0.0, 0.6),
                 st.sets(st.sampled_from(ALL), min_size=1))


@settings(max_examples=40, deadline=None)
@given(st.lists(LOOK, max_size=6), st.integers(0, 1), st.sampled_from(PRIOR_KINDS),
       st.booleans())
def test_the_kept_miss_table_is_the_grid_of_places_bit_for_bit(
        looks: list[tuple[float, float, float, set[str]]], across: int,
        kind: tuple[str, float], may_miss: bool) -> None:
    """The miss chances built by columns and kept per cover equal the place-by-place grid's bits."""
    from rex_bt.knowledge.risk import _covered, _missed

    risk = _risk(attenuation=6.5, may_miss=may_miss)
    scans = [Look(Cuboid((min(a, b), min(a, b), SITE.lo[2]), (max(a, b), max(a, b), 0.0)),
                  z_m, tuple(sorted(kinds))) for a, b, z_m, kinds in looks]
    c = np.arange(0.0127, 1.524, 0.0254)
    z = np.arange(-1.524 + 0.0127, -0.1524, 0.0254)
    material, section = kind
    want = _grid_missed(risk, c, z, across, section / 2, material, section, scans)
    got = _missed(risk.sensors, len(c), tuple(z.tolist()), section / 2, material, section,
                  _covered(c, across, scans), risk.attenuation_db_per_m, risk.may_miss)
    assert got.tobytes() == want.tobytes()
