"""Properties of the realistic ground (issue 13), over drawn seeds, soils and worlds."""

from __future__ import annotations

import math
from dataclasses import replace

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from sim_fixtures import FT, paper_example, pipe_along_x

from rex_bt.interface import ScanCommand
from rex_bt.run.config import RunConfig
from rex_bt.run.runner import run_scenario
from rex_bt.sim.realistic import CLUTTER_RESPONSE, clutter_field, detection_probability
from rex_bt.sim.sensors import cross_section_m, detect_named, footprint_part, range_m
from rex_bt.world.scenario import DEFAULT_SENSORS, load_scenario_text
from rex_bt.world.scenario_types import GroundPhysics
from rex_bt.world.worldgen import generate_world_text

REAL = GroundPhysics(sensing="realistic")
SENSORS = tuple(DEFAULT_SENSORS.values())
FAST = settings(max_examples=5, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def _within(measured: int, n: int, p: float, sigmas: float = 4.5) -> bool:
    """A binomial count within `sigmas` of its expectation (or of 0 and n at the ends)."""
    return abs(measured / n - p) <= sigmas * math.sqrt(max(p * (1 - p), 1.0 / n) / n)


@FAST
@given(seed=st.integers(0, 2**31 - 1), z_m=st.floats(-0.9, 0.3), clutter=st.floats(0.0, 3.0))
def test_the_same_seed_gives_the_same_detections(seed: int, z_m: float, clutter: float) -> None:
    """Any seed, height and clutter: two scans of one ground report the same, tiled or not."""
    physics = replace(REAL, clutter_per_m2=clutter)
    world = replace(paper_example(), physics=physics)
    echoes = clutter_field(seed, world.site.bounds, physics)
    site = world.site.bounds
    whole = ScanCommand(site.with_face(2, 1, min(z_m - 0.05, 0.0)), ("magnetometer", "radar",
                        "sonar"), z_m, 1.0)
    first = detect_named(world.objects, SENSORS, whole, seed, physics, echoes)
    assert first == detect_named(world.objects, SENSORS, whole, seed, physics, echoes)
    names = {n for n, _ in first}
    half = whole.domain.with_face(0, 1, site.center[0])
    other = whole.domain.with_face(0, 0, site.center[0])
    tiles = [detect_named(world.objects, SENSORS, replace(whole, domain=d), seed, physics, echoes)
             for d in (half, other)]
    assert {n for t in tiles for n, _ in t} == names  # tiling changes no draw


@FAST
@given(material=st.sampled_from(["steel", "plastic", "cable", "concrete", "clay_tile"]),
       attenuation=st.floats(0.0, 40.0), depth_ft=st.floats(1.0, 4.5))
def test_the_measured_miss_rate_matches_the_configured_one(
        material: str, attenuation: float, depth_ft: float) -> None:
    """Over many objects, radar reports a line as often as detection_probability says."""
    physics = replace(REAL, radar_attenuation_db_per_m=attenuation)
    line = pipe_along_x("line", "target", material, 3 * FT, depth_ft * FT)  # type: ignore[arg-type]
    radar = DEFAULT_SENSORS["radar"]
    command = ScanCommand(paper_example().site.bounds, ("radar",), 0.1, 1.0)
    part = footprint_part(line, command.domain)
    assert part is not None
    p = detection_probability(radar, material, cross_section_m(part), range_m(part, 0.1), physics)
    n = 400
    lines = tuple(replace(line, name=f"line_{k}") for k in range(n))  # each its own draw
    seen = len(detect_named(lines, (radar,), command, 5, physics))
    assert _within(seen, n, p)


@FAST
@given(density=st.floats(0.5, 4.0), seed=st.integers(0, 10_000))
def test_the_measured_false_alarm_rate_matches_the_configured_clutter(
        density: float, seed: int) -> None:
    """Clutter echoes per m2 match the density, and radar reports its share of them."""
    physics = replace(REAL, clutter_per_m2=density, radar_attenuation_db_per_m=0.0)
    site = paper_example().site.bounds
    area = site.size[0] * site.size[1]
    counts = [len(clutter_field(seed + k, site, physics)) for k in range(40)]
    mean = sum(counts) / len(counts)
    assert abs(mean - density * area) <= 4.5 * math.sqrt(density * area / len(counts))
    echoes = tuple(replace(e, name=f"{e.name}_of_{k}")  # each echo its own draw
                   for k in range(40) for e in clutter_field(seed + k, site, physics))
    radar = DEFAULT_SENSORS["radar"]
    command = ScanCommand(site, ("radar",), 0.1, 1.0)
    expected = [detection_probability(radar, e.material, cross_section_m(e.bounds),
                                      range_m(e.bounds, 0.1), physics, CLUTTER_RESPONSE)
                for e in echoes]
    alarms = len(detect_named((), (radar,), command, seed, physics, echoes))
    n, p = len(echoes), sum(expected) / max(len(echoes), 1)
    assert n > 0 and _within(alarms, n, p)


@settings(max_examples=2, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 500))
def test_no_strike_is_ever_the_planners_on_random_realistic_worlds(seed: int) -> None:
    """Small random realistic worlds under keyhole: every strike, if any, is a sensing one."""
    world = load_scenario_text(generate_world_text(seed, 1, (3.0, 3.0, 3.0), "realistic"))
    stats = run_scenario(world, RunConfig(strategy="volume", rules="keyhole", seed=seed)).stats
    assert stats.strikes_planner == 0
    assert stats.strikes == stats.strikes_undetected + stats.strikes_misplaced
