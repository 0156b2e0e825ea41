"""Realistic sensing (issue 13): seeded misses, false alarms and heavy-tailed, biased errors."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
from sim_fixtures import FT, IN, paper_example, pipe_along_x

from rex_bt.interface import ScanCommand, ScanReport
from rex_bt.sim import SimulatedSite
from rex_bt.sim.realistic import (
    CLUTTER_RESPONSE,
    clutter_field,
    detection_probability,
    face_errors,
)
from rex_bt.sim.sensors import cross_section_m, detect_named, footprint_part, range_m
from rex_bt.world.scenario import DEFAULT_SENSORS
from rex_bt.world.scenario_types import GroundPhysics, Scenario

REAL = GroundPhysics(sensing="realistic")
RADAR = DEFAULT_SENSORS["radar"]
Z_M = 0.1  # the scanner's stand-off above the soil


def realistic(physics: GroundPhysics = REAL, material: str = "plastic") -> Scenario:
    """The paper's site with a plastic target and no other object, in a realistic ground."""
    target = pipe_along_x("line", "target", material, 3 * FT, 2.5 * FT)  # type: ignore[arg-type]
    return replace(paper_example(objects=(target,)), physics=physics)


def scan(scenario: Scenario, seed: int, z_m: float = Z_M) -> ScanReport:
    """One full-site scan with every sensor."""
    site = SimulatedSite(scenario, seed)
    site.send(ScanCommand(scenario.site.bounds, ("magnetometer", "radar", "sonar"), z_m, 10.0))
    site.advance(10.0)
    report = site.poll()
    assert isinstance(report, ScanReport)
    return report


def test_the_same_seed_gives_the_same_detections() -> None:
    """Two sites from one seed report identical scans; other seeds differ somewhere."""
    world = realistic(replace(REAL, clutter_per_m2=2.0))
    assert scan(world, 7) == scan(world, 7)
    assert len({scan(world, s) for s in range(8)}) > 1


def test_measured_miss_rate_matches_the_configured_probability() -> None:
    """Over many seeds radar misses a plastic line as often as detection_probability says."""
    physics = replace(REAL, radar_attenuation_db_per_m=20.0)  # wet: a real chance to miss
    world = realistic(physics)
    obj = world.objects[0]
    command = ScanCommand(world.site.bounds, ("radar",), Z_M, 10.0)
    part = footprint_part(obj, command.domain)
    assert part is not None
    p = detection_probability(RADAR, obj.material, cross_section_m(part), range_m(part, Z_M),
                              physics)
    n = 3000
    seen = sum(bool(detect_named((obj,), (RADAR,), command, s, physics)) for s in range(n))
    assert 0.1 < p < 0.9
    assert abs(seen / n - p) < 4 * math.sqrt(p * (1 - p) / n)


def test_measured_false_alarm_rate_matches_the_configured_clutter() -> None:
    """Clutter density per m2 and the share radar reports of it match their configuration."""
    physics = replace(REAL, radar_attenuation_db_per_m=0.0, clutter_per_m2=1.5)
    world = realistic(physics)
    site = world.site.bounds
    area = site.size[0] * site.size[1]
    command = ScanCommand(site, ("radar",), Z_M, 10.0)
    counts, alarms, expected = [], 0, 0.0
    for seed in range(400):
        clutter = clutter_field(seed, site, physics)
        counts.append(len(clutter))
        named = detect_named((), (RADAR,), command, seed, physics, clutter)
        alarms += len(named)
        for echo in clutter:
            part = footprint_part(echo, site)
            assert part is not None
            expected += detection_probability(RADAR, echo.material, cross_section_m(part),
                                              range_m(part, Z_M), physics, CLUTTER_RESPONSE)
    mean = float(np.mean(counts))
    lam = physics.clutter_per_m2 * area
    assert abs(mean - lam) < 4 * math.sqrt(lam / len(counts))
    assert expected > 100
    assert abs(alarms - expected) < 4 * math.sqrt(expected)  # Bernoulli sum: var <= mean


def test_ideal_ground_has_no_clutter_and_never_misses() -> None:
    """The ideal ground (the default) reports every object in range and nothing else."""
    world = replace(realistic(), physics=GroundPhysics())
    assert all(len(scan(world, s).detections) == 1 for s in range(20))
    assert SimulatedSite(world, 0).clutter == ()


def test_errors_are_unclipped_and_share_a_bias_per_object() -> None:
    """Face errors exceed 3 sigma sometimes; two readings of one object share its bias."""
    physics = replace(REAL, error_dof=1e6, bias=1.0)  # near-Gaussian noise, so variances add
    sigma = 0.01
    a = np.array([face_errors(s, "pipe", "radar", 0.1, sigma, physics) for s in range(2000)])
    b = np.array([face_errors(s, "pipe", "radar", -0.3, sigma, physics) for s in range(2000)])
    assert np.var(a / sigma) > 1.6  # noise (1) plus bias (1)
    assert abs(np.var((a - b) / sigma) - 2.0) < 0.3  # the bias cancels, two noises remain
    heavy = np.array([face_errors(s, "pipe", "radar", 0.1, sigma, replace(REAL, bias=0.0))
                      for s in range(2000)])
    assert (np.abs(heavy) > 3 * sigma).mean() > 0.03  # Student-t(3): ~6 % beyond 3 sigma


def test_radar_sees_less_in_wet_clay_and_more_from_closer() -> None:
    """Attenuation lowers the detection probability, and a shorter range raises it again."""
    dry = detection_probability(RADAR, "plastic", 4 * IN, 1.0, replace(REAL,
                                radar_attenuation_db_per_m=2.0))
    wet = detection_probability(RADAR, "plastic", 4 * IN, 1.0, replace(REAL,
                                radar_attenuation_db_per_m=30.0))
    close = detection_probability(RADAR, "plastic", 4 * IN, 0.3, replace(REAL,
                                  radar_attenuation_db_per_m=30.0))
    assert wet < 0.2 * dry and close > 0.5 * dry
    assert detection_probability(RADAR, "steel", 4 * IN, 1.0, REAL) > dry
