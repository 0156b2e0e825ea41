"""Truth metrics and sensors at the edges: the exposure shell at a wall, the footprint in y."""

from __future__ import annotations

import pytest
from sim_fixtures import FT, IN, paper_example, pipe_along_x, pipe_along_y

from rex_bt.interface import ScanCommand, ScanReport, WorkCommand, WorkPass
from rex_bt.sim import SimulatedSite
from rex_bt.world.geometry import Cuboid
from rex_bt.world.scenario_types import BuriedObject

# The paper's site is 60 in cubed in 1 in cells; its target is a 4 in square pipe 60 in long, so
# a full shell has, per inch of length, 4 top cells and 4 cells on each long side: 12 x 60 = 720.
FULL_SHELL = 12 * 60


def _shell_count(target: BuriedObject) -> int:
    return SimulatedSite(paper_example(objects=(target,)), 0).exposure_shell.count


def test_shell_one_cell_from_the_low_wall_keeps_both_sides() -> None:
    """A target 1 in off the y = 0 wall still has its wall-side column: 720 cells, not 480."""
    target = pipe_along_x("t", "target", "steel", y_m=3 * IN, depth_m=4 * FT)  # y 1..5 in
    assert _shell_count(target) == FULL_SHELL


def test_shell_one_cell_from_the_high_wall_keeps_both_sides() -> None:
    """A target 1 in off the y = 60 in wall has both side columns too (y 55..59 in: 720 cells)."""
    target = pipe_along_x("t", "target", "steel", y_m=57 * IN, depth_m=4 * FT)
    assert _shell_count(target) == FULL_SHELL


@pytest.mark.parametrize("y_in", [2.0, 58.0])
def test_shell_against_a_wall_has_only_the_inner_side(y_in: float) -> None:
    """A target touching a wall has no side outside the site: top and one side, 8 x 60 cells."""
    target = pipe_along_x("t", "target", "steel", y_m=y_in * IN, depth_m=4 * FT)
    assert _shell_count(target) == 8 * 60


def test_shell_of_a_target_at_the_surface_has_no_top() -> None:
    """A target whose top is the ground surface has only its two sides: 8 x 60 cells."""
    target = pipe_along_x("t", "target", "steel", y_m=3 * FT, depth_m=2 * IN)  # z -4..0 in
    assert _shell_count(target) == 8 * 60


def test_shell_of_a_target_along_y_is_its_top_and_x_sides() -> None:
    """A target running along y has the shell across x: 720 cells, counted across its x faces."""
    target = pipe_along_y("t", "target", "steel", x_m=1 * FT, depth_m=4 * FT)
    target = BuriedObject(target.name, "target", "steel", target.bounds, True, 0.0)
    site = SimulatedSite(paper_example(objects=(target,)), 0)
    assert site.exposure_shell.count == FULL_SHELL
    # clearing the soil on the target's +x side (x 14..15 in, all y, its 4 in height) is 1/3
    side = Cuboid((14 * IN, 0.0, -50 * IN), (15 * IN, 60 * IN, -46 * IN))
    site.send(WorkCommand("secondary", "down", side, (WorkPass(side, 1.0),)))
    site.advance(1.0)
    site.poll()
    assert site.metrics().target_exposed_pct == pytest.approx(100.0 / 3)


def test_footprint_clips_a_pipe_along_y_to_the_scanned_foot() -> None:
    """A pipe along y under a 1 ft strip of y is reported over that foot, not its whole 60 in."""
    pipe = pipe_along_y("o", "target", "steel", x_m=2.5 * FT, depth_m=2 * FT)
    scenario = paper_example(objects=(pipe,))
    strip = Cuboid((0.0, 2 * FT, -5 * FT), (5 * FT, 3 * FT, 0.0))
    site = SimulatedSite(scenario, 0)
    site.send(ScanCommand(strip, ("magnetometer", "radar", "sonar"), 0.1, duration_s=1.0))
    site.advance(1.0)
    report = site.poll()
    assert isinstance(report, ScanReport)
    (d,) = report.detections
    u = d.uncertainty_m
    assert u < 3 * IN
    assert d.bounds.lo[1] >= 2 * FT - u and d.bounds.hi[1] <= 3 * FT + u
    assert d.bounds.size[1] == pytest.approx(1 * FT, abs=2 * u)
    # the part under the strip lies within the report grown by its uncertainty
    seen = Cuboid((pipe.bounds.lo[0], 2 * FT, pipe.bounds.lo[2]), (pipe.bounds.hi[0], 3 * FT,
                                                                     pipe.bounds.hi[2]))
    assert d.bounds.inflated(u + 1e-12).contains(seen)


def test_clearing_the_wall_side_column_clears_a_third_of_the_shell() -> None:
    """For a target 1 in off the y = 0 wall, the 1 in column at the wall is its low side's shell."""
    target = pipe_along_x("t", "target", "steel", y_m=3 * IN, depth_m=4 * FT)  # y 1..5 in
    site = SimulatedSite(paper_example(objects=(target,)), 0)
    column = Cuboid((0.0, 0.0, -50 * IN), (60 * IN, 1 * IN, -46 * IN))
    site.send(WorkCommand("secondary", "down", column, (WorkPass(column, 1.0),)))
    site.advance(1.0)
    site.poll()
    assert site.metrics().target_exposed_pct == pytest.approx(100.0 / 3)
