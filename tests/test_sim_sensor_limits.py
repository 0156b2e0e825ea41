"""Sensor limits at their edges: at range, the smallest size, ferrous only by the magnetometer."""

from __future__ import annotations

from sim_fixtures import FT, IN, paper_example, pipe_along_x

from rex_bt.interface import ScanCommand, ScanReport
from rex_bt.sim import SimulatedSite
from rex_bt.sim.sensors import can_see, footprint_part
from rex_bt.world.geometry import Cuboid
from rex_bt.world.scenario_types import BuriedObject, SensorSpec

RADAR = SensorSpec("radar", max_range_m=2.5, accuracy_m=0.03, min_size_at_1m_m=0.03)


def _pipe_with_top_at(top_z_m: float, side_m: float = 0.25) -> BuriedObject:
    bounds = Cuboid((0.0, 0.5, top_z_m - side_m), (1.5, 0.5 + side_m, top_z_m))
    return BuriedObject("p", "target", "steel", bounds, True, 0.0)


def test_an_object_exactly_at_the_maximum_range_is_seen() -> None:
    """`max_range_m` is the deepest stand-off still seen; a millimetre further is not."""
    at = _pipe_with_top_at(-2.5)
    beyond = _pipe_with_top_at(-2.501)
    assert can_see(RADAR, at, at.bounds, 0.0)
    assert not can_see(RADAR, beyond, beyond.bounds, 0.0)


def test_the_smallest_cross_section_grows_with_range() -> None:
    """At 2 m the radar needs 6 cm of cross-section: 6 cm is seen, 5.9 cm is not."""
    seen = _pipe_with_top_at(-2.0, side_m=0.06)
    small = _pipe_with_top_at(-2.0, side_m=0.059)
    assert can_see(RADAR, seen, seen.bounds, 0.0)
    assert not can_see(RADAR, small, small.bounds, 0.0)


def test_without_a_magnetometer_ferrous_is_unknown() -> None:
    """Radar and sonar alone say nothing of ferrous, even of a plastic pipe sonar cannot see."""
    plastic = pipe_along_x("main", "target", "plastic", y_m=3 * FT, depth_m=2 * FT)
    scenario = paper_example(objects=(plastic,))
    site = SimulatedSite(scenario, 0)
    site.send(ScanCommand(scenario.site.bounds, ("radar", "sonar"), 0.1, 1.0))
    site.advance(1.0)
    report = site.poll()
    assert isinstance(report, ScanReport)
    (d,) = report.detections
    assert d.source == "radar" and d.ferrous is None


def test_an_object_beside_the_footprint_is_not_under_it() -> None:
    """A pipe wholly at y < 1 ft is outside a scan of y 2..3 ft, in both directions of x."""
    pipe = pipe_along_x("p", "target", "steel", y_m=6 * IN, depth_m=2 * FT)
    strip = Cuboid((0.0, 2 * FT, -5 * FT), (5 * FT, 3 * FT, 0.0))
    assert footprint_part(pipe, strip) is None
    part = footprint_part(pipe, Cuboid((1 * FT, 0.0, -5 * FT), (2 * FT, 1 * FT, 0.0)))
    assert part is not None and part.lo[0] == 1 * FT and part.hi[0] == 2 * FT
    assert part.lo[2] == pipe.bounds.lo[2] and part.hi[2] == pipe.bounds.hi[2]
