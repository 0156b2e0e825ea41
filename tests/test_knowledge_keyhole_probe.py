"""The keyhole's air-knife probe: one knife element long; a cut-off face bounded by the section."""

from __future__ import annotations

from pathlib import Path

from rex_bt.knowledge.keyhole_probe import opened_floor, probe_span, probed_target
from rex_bt.knowledge.rulebook import load_rulebook
from rex_bt.knowledge.site_frame import TargetFrame
from rex_bt.run.config import RunConfig
from rex_bt.run.runner import run_scenario, run_world
from rex_bt.world.geometry import Cuboid
from rex_bt.world.scenario import load_scenario_text
from rex_bt.world.units import IN_M
from rex_bt.world.worldgen import generate_world_text

REPO = Path(__file__).resolve().parents[1]
SITE = Cuboid((0.0, 0.0, -1.5), (1.5, 1.5, 0.0))


def _frame(target: Cuboid) -> TargetFrame:
    return TargetFrame(1, 0, 1, SITE, target)


def test_the_probe_is_the_stretch_start_one_length_long() -> None:
    """A probe length cuts the auger's stretch to its first part; 0 or a longer one keeps it."""
    assert probe_span((0.1, 0.4), 0.1) == (0.1, 0.2)
    assert probe_span((0.1, 0.4), 0.0) == (0.1, 0.4)
    assert probe_span((0.1, 0.15), 0.1) == (0.1, 0.15)


def test_the_keyhole_rulebook_probes_one_knife_element() -> None:
    """keyhole.yaml sets the probe to 4 in, the air knife's element along."""
    assert abs(load_rulebook("keyhole").keyhole.probe_length_m - 4 * IN_M) < 1e-9


def test_a_face_cut_off_by_the_probe_wall_lies_one_section_from_the_seen_face() -> None:
    """Seen 47 to 52.5 in, 47 on the probe's wall: an 8 in pipe starts at 44 in, not at 39.8."""
    i = IN_M
    coarse = Cuboid((39.8 * i, 0.0, -54.1 * i), (57.3 * i, 1.5, -39.7 * i))
    probe = Cuboid((47.0 * i, 0.0, -54.2 * i), (59.3 * i, 0.3, -33.2 * i))
    seen = Cuboid((47.0 * i, 0.0, -51.5 * i), (52.5 * i, 1.5, -42.5 * i))
    box = probed_target(_frame(seen), coarse, probe, 8 * i, 0.5 * i)
    assert abs(box.lo[0] - 44.0 * i) < 1e-9 and box.hi[0] == seen.hi[0]
    assert probed_target(_frame(seen), coarse, probe, None, 0.5 * i).lo[0] == coarse.lo[0]


def test_both_faces_cut_off_keep_the_coarse_bounds() -> None:
    """A target wider than the probe: neither face was seen, so both keep the coarse bounds."""
    i = IN_M
    coarse = Cuboid((40.0 * i, 0.0, -50 * i), (56.0 * i, 1.5, -40 * i))
    probe = Cuboid((44.0 * i, 0.0, -52 * i), (52.0 * i, 0.3, -30 * i))
    seen = Cuboid((44.0 * i, 0.0, -49 * i), (52.0 * i, 1.5, -41 * i))
    box = probed_target(_frame(seen), coarse, probe, 8 * i, 0.5 * i)
    assert (box.lo[0], box.hi[0]) == (coarse.lo[0], coarse.hi[0])


def test_a_rock_beside_the_target_costs_no_air_knife_slab_from_the_surface() -> None:
    """Random world 13 (the auger kept off by a rock): exposed, no strike, within 28 minutes."""
    scenario = load_scenario_text(generate_world_text(13), "<random 13>")
    result = run_scenario(scenario, RunConfig(rules="keyhole", seed=11))
    assert result.outcome == "exposed" and result.stats.strikes == 0
    assert result.stats.target_exposed_pct == 100.0
    assert result.stats.sim_time_s <= 28 * 60


def test_field_case_within_fifteen_minutes() -> None:
    """Field case (3 x 4 x 4 ft) under keyhole: exposed, no strike, in at most 15 minutes."""
    result = run_world(REPO / "worlds/rex_field.yaml", RunConfig(rules="keyhole"))
    assert result.outcome == "exposed" and result.stats.strikes == 0
    assert result.stats.sim_time_s <= 15 * 60


def test_the_air_knife_probes_where_the_auger_cannot_reach_the_target() -> None:
    """Random world 23 (a line right above the target): the knife probes first, in <= 25 min."""
    scenario = load_scenario_text(generate_world_text(23), "<random 23>")
    result = run_scenario(scenario, RunConfig(rules="keyhole", seed=11))
    rules = [s.rule for s in result.steps]
    assert result.outcome == "exposed" and result.stats.strikes == 0
    assert result.stats.target_exposed_pct == 100.0
    secondary = [s.rule for s in result.steps if s.activity == "secondary"]
    assert secondary[0] == "keyhole::probe", rules
    assert result.stats.sim_time_s <= 25 * 60


def test_the_opened_floor_needs_one_block_over_the_whole_footprint() -> None:
    """Layers count down from the top only while one block covers the probe's whole footprint."""
    from rex_bt.knowledge.trench import AugerBlock

    top = AugerBlock(1, (0.0, 1.0), (0.0, 0.4), (-0.2, 0.0), (), ())
    narrow = AugerBlock(2, (0.0, 1.0), (0.1, 0.4), (-0.5, -0.2), (), ())
    assert opened_floor([top, narrow], (0.0, 0.1), (0.05, 0.3), 0.0) == -0.2
    assert opened_floor([top, narrow], (0.0, 0.1), (0.1, 0.3), 0.0) == -0.5
    assert opened_floor([narrow], (0.0, 0.1), (0.1, 0.3), 0.0) == 0.0


def test_the_keyhole_knife_trench_reaches_one_inch_past_the_target() -> None:
    """keyhole.yaml: 1 in past the probed target, and a 2 in line is still wholly exposed.

    0.75 in was tried: on `parallel_plastic_wet_clay` the close view placed the line half an
    inch off, the trench missed a side of its shell, and the clear-up cost 15 minutes.
    """
    assert abs(load_rulebook("keyhole").keyhole.margin_m - IN_M) < 1e-9
    scenario = load_scenario_text(generate_world_text(17), "<random 17>")  # a 2 in line
    result = run_scenario(scenario, RunConfig(rules="keyhole", seed=11))
    assert result.outcome == "exposed" and result.stats.strikes == 0
    assert result.stats.target_exposed_pct == 100.0


def test_a_probe_deeper_than_the_lance_keeps_the_whole_stretch() -> None:
    """Deeper than the lance's shank (as the robot's lance geometry), the probe is not cut short."""
    from rex_bt.knowledge.keyhole_probe import LANCE_SHANK_M
    from robot.tools.secondary import GEOMETRY

    assert GEOMETRY.shank_length_m == LANCE_SHANK_M
    assert probe_span((0.0, 0.3), 0.1, LANCE_SHANK_M - 0.01) == (0.0, 0.1)
    assert probe_span((0.0, 0.3), 0.1, LANCE_SHANK_M + 0.01) == (0.0, 0.3)
