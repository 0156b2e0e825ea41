"""The floor (sim/floor.py): the narrowest exposing trench and its time, against hand counts."""

from __future__ import annotations

from pathlib import Path

import pytest

from rex_bt.run.config import RunConfig
from rex_bt.sim import SimulatedSite
from rex_bt.world.scenario import load_scenario, load_scenario_text

REPO = Path(__file__).resolve().parents[1]
IN3_M3 = 0.0254**3


def _floor(scenario_path: str):  # type: ignore[no-untyped-def]
    return SimulatedSite(load_scenario(REPO / scenario_path), 0).floor


def test_paper_example_floor_by_hand() -> None:
    """Paper: an 8 in knife-wide trench 50 in deep over 60 in, less the two pipes' cells."""
    floor = _floor("worlds/paper_example.yaml")
    # shell 6 cells wide < the 8 in air knife; surface to the target's bottom at 50 in
    trench_in3 = 8 * 50 * 60 - 4 * 4 * 60 - 4 * 8 * 4  # less the gas main's and water line's cells
    assert floor.volume_m3 == pytest.approx(trench_in3 * IN3_M3)
    assert floor.pct == pytest.approx(100 * trench_in3 / 60**3)
    # inside a 6 in zone: the gas main's (40..50 in deep) and the water line's (16 in along x,
    # 22..38 in deep); the two do not meet
    secondary_in3 = (8 * 10 * 60 - 4 * 4 * 60) + (8 * 16 * 16 - 4 * 8 * 4)
    assert floor.secondary_m3 == pytest.approx(secondary_in3 * IN3_M3)
    scan_s = 3 * 1.524 / 0.1  # three 0.6 m lanes along the 5 ft site at 0.1 m/s
    assert floor.scan_s == pytest.approx(scan_s)
    assert floor.tool_changes == 2  # scanner -> auger -> air knife
    want_s = (secondary_in3 * IN3_M3 / 0.0005 + (trench_in3 - secondary_in3) * IN3_M3 / 0.003
              + 2 * 90 + scan_s)
    assert floor.time_s == pytest.approx(want_s)


def test_field_case_floor_by_hand() -> None:
    """Field case: a 6-cell shell (wider than the 4 in knife), a cable across at 30 in."""
    floor = _floor("worlds/rex_field.yaml")
    trench_in3 = 6 * 44 * 48 - 4 * 4 * 48 - 6 * 2 * 2  # less the service's and the cable's cells
    assert floor.pct == pytest.approx(100 * trench_in3 / (36 * 48 * 48))
    target_zone = 6 * 10 * 48 - 4 * 4 * 48  # 34..44 in deep
    cable_zone = 6 * 14 * 14 - 6 * 2 * 2  # 14 in along y, 23..37 in deep
    both = 6 * 14 * 3  # 34..37 in deep under the cable's zone
    secondary_in3 = target_zone + cable_zone - both
    assert floor.secondary_m3 == pytest.approx(secondary_in3 * IN3_M3)
    scan_s = 3 * 0.9144 / 0.1  # 4 ft across in three lanes, each 3 ft long
    want_s = (secondary_in3 * IN3_M3 / 0.0005 + (trench_in3 - secondary_in3) * IN3_M3 / 0.003
              + 2 * 90 + scan_s)
    assert floor.time_s == pytest.approx(want_s)


WALL_WORLD = """
name: wall_pipe
units: in
site: {length_x: 60, width_y: 60, depth: 60}
tools:
  secondary: {kind: air_knife, reach: [8 in, 8 in, 8 in], rate: 0.0005 m3/s, tolerance: 0 in}
objects:
  - name: target
    role: target
    material: steel
    two_point: {from: [0, 2, 20], to: [60, 2, 20], section: [2, 2]}
    map: {uncertainty: 1 in}
"""


def test_floor_slides_inside_the_site_at_a_wall() -> None:
    """A pipe 1 in off the wall: the 8 in trench is slid inside the site, y 0 to 8 in."""
    floor = SimulatedSite(load_scenario_text(WALL_WORLD, "<wall>"), 0).floor
    trench_in3 = 8 * 21 * 60 - 2 * 2 * 60  # surface to the pipe's bottom at 21 in
    assert floor.volume_m3 == pytest.approx(trench_in3 * IN3_M3)
    secondary_in3 = 8 * 8 * 60 - 2 * 2 * 60  # its 6 in zone starts 13 in down
    assert floor.secondary_m3 == pytest.approx(secondary_in3 * IN3_M3)
    assert floor.primary_m3 == pytest.approx((trench_in3 - secondary_in3) * IN3_M3)


def test_floor_is_in_the_run_statistics() -> None:
    """`rex run --json` carries floor_pct and time_floor_s; the listing says them in new lines."""
    from rex_bt.report import format_stats
    from rex_bt.run.runner import run_world

    result = run_world(REPO / "worlds/rex_field.yaml", RunConfig(rules="keyhole"))
    stats = result.as_json()["stats"]
    assert stats["floor_pct"] == pytest.approx(100 * 11880 / (36 * 48 * 48), abs=1e-4)
    assert stats["time_floor_s"] > 0
    text = format_stats(result)
    ratio = result.stats.excavated_pct / result.stats.floor_pct
    assert f"  floor               14.3 % of the site (excavated {ratio:.1f}x)" in text
    assert "  time floor          0:05:5" in text


def test_a_vacuum_on_the_truck_makes_the_floor_no_slower() -> None:
    """The floor's zone soil goes at the fastest non-destructive rate: the vacuum's, if carried."""
    text = (REPO / "worlds" / "vacuum_keyhole.yaml").read_text()
    with_vacuum = SimulatedSite(load_scenario_text(text, "v.yaml"), 0).floor
    without = SimulatedSite(load_scenario_text(text.replace("tools:\n  vacuum: {}", ""),
                                               "v.yaml"), 0).floor
    assert with_vacuum.volume_m3 == without.volume_m3 and with_vacuum.secondary_m3 > 0
    saved_s = with_vacuum.secondary_m3 * (1 / 0.0005 - 1 / 0.00075)  # air knife, vacuum rates
    assert without.time_s - with_vacuum.time_s == pytest.approx(saved_s)
def test_paper_example_tool_floor_by_hand() -> None:
    """Tool floor (issue 24): the 12 in auger's part outside the zones, 2 in more each side."""
    floor = _floor("worlds/paper_example.yaml")
    trench_in3 = 8 * 50 * 60 - 4 * 4 * 60 - 4 * 8 * 4
    # the 12 in trench's two extra 2 in strips, surface to the gas main's zone at 40 in, less
    # the water line's zone (16 in along x, 22..38 in deep) they cross
    auger_in3 = 4 * 40 * 60 - 4 * 16 * 16
    assert floor.tool_pct == pytest.approx(100 * (trench_in3 + auger_in3) / 60**3)
    assert floor.tool_pct is not None and floor.tool_pct > floor.pct
