"""Tests of the arm's meshcat nodes: a re-parked truck carries every node with its base."""

from __future__ import annotations

import math

import numpy as np

from rex_bt.viz.robot_view import RobotView
from robot.model import RexArm, TruckPlacement


def test_a_moved_base_places_every_node_as_an_arm_built_there_would() -> None:
    """Moved to (1, -2, 90 deg), the nodes' poses are those of an arm loaded at that place."""
    view = RobotView(RexArm.load(TruckPlacement(-0.9, 0.75, 0.0)))
    there = RobotView(RexArm.load(TruckPlacement(1.0, -2.0, math.pi / 2)))
    q = np.zeros(view.model.nq)
    view.move_base(1.0, -2.0, math.pi / 2)
    moved, expected = view.poses(q), there.poses(q)
    assert moved.keys() == expected.keys()
    for path, pose in moved.items():
        assert np.allclose(pose, expected[path], atol=1e-9), path
