"""Tests for robot.blend's work per plan: few ruckig problems, solved once; states read once."""

from __future__ import annotations

from collections import Counter

import numpy as np
import pytest
from robot_fixtures import arm
from ruckig import InputParameter, Ruckig, Trajectory

import robot.blend_search as blend_search
from robot.blend import plan_blended, segment_samples
from robot.model import RexArm
from robot.motion import limits_of

__all__ = ["arm"]


def _chain(arm: RexArm) -> np.ndarray:
    """Six waypoints that keep every joint's direction: every via is passed moving."""
    span = arm.q_upper - arm.q_lower
    start = arm.q_lower + 0.3 * span
    return start + np.arange(6)[:, None] * (0.04 * span)


def test_a_blend_without_refusals_solves_no_ruckig_problem_twice(
        arm: RexArm, monkeypatch: pytest.MonkeyPatch) -> None:
    """Each via's stop candidate is the look-ahead already solved for it, not solved again."""
    problems: Counter[tuple[tuple[float, ...], ...]] = Counter()

    class Counting(Ruckig):
        def calculate(self, inp: InputParameter, traj: Trajectory) -> object:
            problems[(tuple(inp.current_position), tuple(inp.current_velocity),
                      tuple(inp.target_position), tuple(inp.target_velocity))] += 1
            return super().calculate(inp, traj)

    monkeypatch.setattr(blend_search, "Ruckig", Counting)
    blended = plan_blended(_chain(arm), limits_of(arm))
    assert blended.vias_blended == 4
    assert problems and max(problems.values()) == 1


def test_a_via_is_ranked_by_four_ruckig_problems(arm: RexArm,
                                                 monkeypatch: pytest.MonkeyPatch) -> None:
    """Without refusals a via costs four ruckig problems: two speeds, each with its look-ahead.

    (Its stop is the look-ahead solved at the via before; the last segment ends at rest.)
    """
    solved: list[int] = []

    class Counting(Ruckig):
        def calculate(self, inp: InputParameter, traj: Trajectory) -> object:
            solved.append(1)
            return super().calculate(inp, traj)

    monkeypatch.setattr(blend_search, "Ruckig", Counting)
    blended = plan_blended(_chain(arm), limits_of(arm))
    assert blended.vias_blended == 4
    assert len(solved) == 4 * 4  # segments 0 to 3 ranked, each to the next via and beyond


class _Reading:
    """A ruckig segment whose states are counted as they are read."""

    def __init__(self, seg: Trajectory) -> None:
        self.seg, self.duration, self.reads = seg, seg.duration, 0

    def at_time(self, t: float) -> object:
        self.reads += 1
        return self.seg.at_time(t)


def test_segment_samples_read_each_state_once(arm: RexArm) -> None:
    """A segment's samples read ruckig once per sample and once for its start, no more."""
    wps = _chain(arm)
    blended = plan_blended(wps, limits_of(arm))
    radii = np.ones(7)
    for seg in blended.trajectory.segments:
        reading = _Reading(seg)
        qs = segment_samples(reading, radii, limits_of(arm).a_max, 0.01)
        assert len(qs) > 10
        assert reading.reads == len(qs) + 1
        assert np.array_equal(qs[-1], seg.at_time(seg.duration)[0])
