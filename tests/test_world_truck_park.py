"""Tests of a movable truck in a world file (issue 24): its region, its move time, bad input."""

from __future__ import annotations

from pathlib import Path

import pytest

from rex_bt.cli import main
from rex_bt.errors import WorldFileError
from rex_bt.world.input_limits import arm_reach_bound_m
from rex_bt.world.scenario import load_scenario_text

PAPER = (Path(__file__).resolve().parent.parent / "worlds" / "paper_example.yaml").read_text()
FIXED = "truck: {x: -0.9 m, y: 2.5, yaw: 0 deg}"


def _truck(fields: str) -> str:
    """The paper example with its truck line's fields replaced."""
    assert FIXED in PAPER
    return PAPER.replace(FIXED, "truck: {x: -0.9 m, y: 2.5, yaw: 0 deg, " + fields + "}", 1)


def test_a_truck_is_fixed_unless_the_world_says_it_may_move() -> None:
    """The paper example's truck is not movable, with no region and no move time."""
    truck = load_scenario_text(PAPER, "paper.yaml").truck
    assert (truck.movable, truck.park_regions, truck.move_time_s) == (False, (), 0.0)


def test_a_movable_truck_reads_its_region_in_the_file_unit_and_its_move_time() -> None:
    """Region bounds in feet become metres; `move_time: 5 min` is 300 s; a list is many boxes."""
    truck = load_scenario_text(_truck(
        "movable: true, region: [{x: [-5, -3], y: [0, 5]}, {x: [0, 5], y: [-5, -3]}], "
        "move_time: 5 min"), "m.yaml").truck
    assert truck.movable and truck.move_time_s == 300.0
    assert [list(r) for r in truck.park_regions] == [
        pytest.approx([-1.524, -0.9144, 0.0, 1.524]), pytest.approx([0.0, 1.524, -1.524, -0.9144])]
    seconds = load_scenario_text(_truck(
        "movable: true, region: {x: [-5, -3], y: [0, 5]}, move_time_s: 90"), "m.yaml").truck
    assert seconds.move_time_s == 90.0 and len(seconds.park_regions) == 1


@pytest.mark.parametrize(("fields", "says"), [
    ("movable: true", "truck.region: expected the region a movable truck may park in"),
    ("movable: true, region: {x: [-5, 1], y: [0, 5]}",
     "truck.region: expected a park region off the site's footprint (the truck parks beside "
     "the site, never over it), found a region over the site"),
    ("movable: true, region: {x: [-60, -40], y: [0, 5]}",
     "truck.region: expected a park region within the arm's reach of the site"),
    ("movable: true, region: {x: [-3, -5], y: [0, 5]}",
     "truck.region.x: expected min <= max, found [-3 ft, -5 ft]"),
    ("movable: true, region: [{x: [-5, -3], y: [0, 5]}, {x: [2, 3], y: [1, 2]}]",
     "truck.region[1]: expected a park region off the site's footprint"),
    ("movable: true, region: {x: [-5, -3], y: [0, 5]}, move_time: -1 min",
     "truck.move_time: expected a value from 0 to 14400 s, found -60 s"),
])
def test_a_park_region_the_truck_cannot_use_is_refused(fields: str, says: str) -> None:
    """Over the site, beyond every reach, inverted, or with a bad move time: one message."""
    with pytest.raises(WorldFileError) as err:
        load_scenario_text(_truck(fields), "bad.yaml")
    assert says in str(err.value) and "\n" not in str(err.value)


def test_the_reach_bound_is_the_arm_chain_read_from_the_urdf() -> None:
    """The bound lies past the envelope's wrist radius plus the longest tool, below 8 m."""
    assert 6.5 < arm_reach_bound_m() < 8.0


def test_rex_validate_refuses_a_region_over_the_site_in_one_line_with_status_2(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """`rex validate` on a region over the site: exit 2, one line naming file and field."""
    path = tmp_path / "over.yaml"
    path.write_text(_truck("movable: true, region: {x: [-5, 1], y: [0, 5]}"))
    status = main(["validate", str(path)])
    out, err = capsys.readouterr()
    assert status == 2 and out == ""
    assert err.count("\n") == 1 and f"{path}:" in err and "truck.region: expected" in err
