"""Tests for robot.tools: the local planners tile the work volume in the documented order."""

from __future__ import annotations

import pytest

from robot.clearance import Box
from robot.errors import RobotError, UnknownHeading
from robot.tools import primary, scanner, secondary

VOLUME = Box((0.0, 0.0, -0.6), (0.9, 0.6, 0.0), "v")


@pytest.mark.parametrize("heading", ["down", "+x", "-x", "+y", "-y"])
def test_passes_tile_the_volume(heading: str) -> None:
    """The swept boxes of every heading add up to the work volume exactly."""
    plans = primary.plan_passes(VOLUME, heading, (0.3, 0.3, 0.2))
    assert sum(p.swept.volume_m3 for p in plans) == pytest.approx(VOLUME.volume_m3)
    for p in plans:
        assert p.targets and all(t.axis == pytest.approx(p.targets[0].axis) for t in p.targets)


def test_digging_down_goes_layer_by_layer_from_the_top() -> None:
    """Going down, each pass's floor is never above the previous one's; targets sit on it."""
    plans = secondary.plan_passes(VOLUME, "down", (0.3, 0.3, 0.2))
    floors = [p.swept.lo[2] for p in plans]
    assert floors == sorted(floors, reverse=True) and floors[0] == pytest.approx(-0.2)
    assert all(t.position_m[2] == pytest.approx(p.swept.lo[2]) for p in plans for t in p.targets)


def test_a_horizontal_face_advances_along_the_heading() -> None:
    """Heading -y starts at the high-y face and moves toward y = 0, targets pointing -y."""
    plans = secondary.plan_passes(VOLUME, "-y", (0.3, 0.3, 0.2))
    starts = [p.swept.lo[1] for p in plans]
    assert starts == sorted(starts, reverse=True) and starts[0] == pytest.approx(0.4)
    assert plans[0].targets[0].axis == (0.0, -1.0, 0.0)


def test_scanner_sweeps_lanes_at_the_standoff() -> None:
    """The scanner covers the footprint in head-wide lanes, at the stand-off, facing down."""
    plans = scanner.plan_passes(VOLUME, "down", (0.6, 0.3, 0.1))
    assert len(plans) == 2
    assert all(t.position_m[2] == pytest.approx(0.1) and t.axis == (0.0, 0.0, -1.0)
               for p in plans for t in p.targets)
    assert plans[1].targets[0].position_m[0] > plans[1].targets[-1].position_m[0]  # boustrophedon
    with pytest.raises(RobotError, match="looks down only"):
        scanner.plan_passes(VOLUME, "+x", (0.6, 0.3, 0.1))


def test_bad_heading_and_element_are_refused() -> None:
    """An unknown heading lists the valid ones; a non-positive element size is refused."""
    with pytest.raises(UnknownHeading, match=r"down, \+x"):
        primary.plan_passes(VOLUME, "up", (0.3, 0.3, 0.2))
    with pytest.raises(RobotError, match="positive"):
        primary.plan_passes(VOLUME, "down", (0.3, 0.0, 0.2))
