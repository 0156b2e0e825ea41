"""Sensor physics: materials, size and range limits, precision with range, fusion, faults."""

from __future__ import annotations

import pytest
from sim_fixtures import FT, IN, paper_example, pipe_along_x, pipe_along_y

from rex_bt.interface import Detection, ScanCommand, ScanReport
from rex_bt.sim import SimulatedSite
from rex_bt.world.geometry import Cuboid
from rex_bt.world.scenario_types import BuriedObject, Fault, Scenario

ALL = ("magnetometer", "radar", "sonar")
SURFACE_Z_M = 0.1  # the scanner's stand-off above the soil


def scan(
    scenario: Scenario,
    sensors: tuple[str, ...] = ALL,
    z_m: float = SURFACE_Z_M,
    seed: int = 0,
    domain: Cuboid | None = None,
) -> ScanReport:
    """Run one scan over `domain` (the whole site by default) and return its report."""
    site = SimulatedSite(scenario, seed)
    site.send(ScanCommand(domain or scenario.site.bounds, sensors, z_m, duration_s=10.0))
    site.advance(10.0)
    report = site.poll()
    assert isinstance(report, ScanReport)
    return report


def alone(*objects: BuriedObject, depth_ft: float = 5.0) -> Scenario:
    """Build the paper's site holding only `objects` (the first is the target)."""
    return paper_example(objects=objects, depth_ft=depth_ft)


def contains_truth(d: Detection, truth: Cuboid) -> bool:
    """Tell whether the truth lies within the detection grown by its uncertainty."""
    return d.bounds.inflated(d.uncertainty_m + 1e-12).contains(truth)


def test_magnetometer_misses_plastic() -> None:
    """A plastic pipe is invisible to the magnetometer, seen by radar, and reported non-ferrous."""
    scenario = alone(pipe_along_x("main", "target", "plastic", y_m=3 * FT, depth_m=4 * FT))
    assert scan(scenario, ("magnetometer",)).detections == ()
    (seen,) = scan(scenario, ALL).detections
    assert seen.source == "radar" and seen.ferrous is False


def test_sonar_misses_plastic_sees_steel() -> None:
    """Sonar sees the hard steel pipe at 2 ft but not a plastic one."""
    steel = alone(pipe_along_x("main", "target", "steel", y_m=3 * FT, depth_m=2 * FT))
    plastic = alone(pipe_along_x("main", "target", "plastic", y_m=3 * FT, depth_m=2 * FT))
    assert len(scan(steel, ("sonar",)).detections) == 1
    assert scan(plastic, ("sonar",)).detections == ()


def test_radar_misses_small_deep_pipe_sees_large_one() -> None:
    """At 4 ft, radar misses a 1 in pipe but sees a 4 in one."""
    small = alone(pipe_along_x("p", "target", "steel", y_m=3 * FT, depth_m=4 * FT, side_m=1 * IN))
    large = alone(pipe_along_x("p", "target", "steel", y_m=3 * FT, depth_m=4 * FT))
    assert scan(small, ("radar",)).detections == ()
    assert len(scan(large, ("radar",)).detections) == 1


def test_closer_scan_is_tighter() -> None:
    """A scan from 2 ft down reports a smaller uncertainty than one from the surface, both true."""
    scenario = paper_example()
    target = scenario.target.bounds
    far = scan(scenario, z_m=SURFACE_Z_M).detections
    near = scan(scenario, z_m=-2 * FT + SURFACE_Z_M).detections
    d_far = next(d for d in far if d.bounds.overlaps(target))
    d_near = next(d for d in near if d.bounds.overlaps(target))
    assert d_near.uncertainty_m < 0.6 * d_far.uncertainty_m  # range 0.66 m vs 1.27 m
    assert contains_truth(d_far, target) and contains_truth(d_near, target)


def test_nothing_sees_12_ft_down() -> None:
    """An object 12 ft down is beyond every sensor's range."""
    deep = alone(pipe_along_x("p", "target", "steel", y_m=3 * FT, depth_m=12 * FT), depth_ft=13.0)
    assert scan(deep).detections == ()


def test_one_fused_detection_per_object() -> None:
    """Three sensors seeing two pipes give two detections, each with the best sensor's precision."""
    scenario = paper_example()
    report = scan(scenario)
    assert len(report.detections) == 2
    # the obstruction's top is 28 in down: radar (3 cm/m) is the most precise that sees it
    obstruction = next(d for d in report.detections if d.bounds.size[1] > 1.0)
    assert obstruction.source == "radar" and obstruction.ferrous is True
    assert obstruction.uncertainty_m == pytest.approx(3 * 0.03 * (28 * IN + SURFACE_Z_M))


def test_truth_within_uncertainty_over_many_seeds() -> None:
    """For every seed, each true object lies within its detection grown by the uncertainty."""
    scenario = paper_example()
    truths = [o.bounds for o in sorted(scenario.objects, key=lambda o: o.name)]
    for seed in range(40):
        detections = scan(scenario, seed=seed).detections
        assert len(detections) == 2
        for d, truth in zip(detections, truths, strict=True):
            assert contains_truth(d, truth)


def test_only_the_footprint_is_reported() -> None:
    """A scan over the first foot of x reports the target clipped there, not the obstruction."""
    scenario = paper_example()
    domain = Cuboid((0.0, 0.0, -5 * FT), (1 * FT, 5 * FT, 0.0))
    (d,) = scan(scenario, domain=domain).detections
    assert d.bounds.hi[0] <= 1 * FT + d.uncertainty_m
    assert d.bounds.inflated(d.uncertainty_m).contains(
        Cuboid((0.0, *scenario.target.bounds.lo[1:]), (1 * FT, *scenario.target.bounds.hi[1:]))
    )


def test_failed_and_unknown_sensors_are_reported() -> None:
    """A failed magnetometer and an unfitted sensor appear in faults; the rest still scan."""
    scenario = paper_example(faults=(Fault("scanner_fault", 0.0, None, "magnetometer"),))
    report = scan(scenario, ("magnetometer", "radar", "lidar"))
    assert report.sensors_used == ("radar",)
    assert report.faults[0] == "magnetometer: failed"
    assert report.faults[1].startswith("lidar: not fitted")
    assert len(report.detections) == 2
    assert all(d.ferrous is None for d in report.detections)


def test_whole_scanner_fault_sees_nothing() -> None:
    """A scanner fault without a sensor name disables every sensor while it lasts."""
    scenario = paper_example(faults=(Fault("scanner_fault", 0.0, 100.0, ""),))
    report = scan(scenario)
    assert report.detections == () and len(report.faults) == 3


def test_same_seed_same_reports_different_seed_different_noise() -> None:
    """Scans are bit-identical for one seed and differ for another."""
    scenario = paper_example()
    assert scan(scenario, seed=7) == scan(scenario, seed=7)
    assert scan(scenario, seed=7) != scan(scenario, seed=8)


def test_obstruction_alone_is_seen_from_the_surface() -> None:
    """The paper's unmapped cast-iron line is found by the first surface scan."""
    scenario = alone(
        pipe_along_x("t", "target", "steel", y_m=3 * FT, depth_m=4 * FT),
        pipe_along_y("o", "obstruction", "cast_iron", x_m=2.5 * FT, depth_m=2.5 * FT),
    )
    assert len(scan(scenario, ("magnetometer",)).detections) == 2


def test_objects_above_the_array_are_not_seen() -> None:
    """From 3 ft down the obstruction (2.5 ft down) is above the array; only the target is seen."""
    scenario = paper_example()
    (d,) = scan(scenario, z_m=-3 * FT).detections
    assert d.bounds.overlaps(scenario.target.bounds)
