"""plan_motion's legs checked as one path plan what checking target by target plans.

The reference below is plan_motion's loop as it was before session 4: each target through
`reach_target` alone (its own IK, its straight leg checked alone, then detour and variants), the
closest approach folded over the targets. Random target sequences near a buried pipe, a cable
with a wide tolerance and a hole's walls must give the same plan or the same failure.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pytest
from robot_fixtures import DOWN, SITE, arm

from robot.clearance import Box, ClearanceChecker, ClearanceReport
from robot.leg_sampling import leg_samples
from robot.model import RexArm
from robot.motion import MIN_STEP_M, MotionFailure, MotionPlan, ToolTarget, plan_motion
from robot.motion_legs import reach_target, straight_ahead
from robot.motion_ways import variants

__all__ = ["arm"]
OBSTACLES = [Box((0.0, 0.9, -1.3), (1.524, 1.0, -1.2), "pipe", 0.0),
             Box((0.7, 0.0, -0.86), (0.8, 1.524, -0.76), "cable", 0.15)]
FREE = [Box((0.2, 0.2, -0.6), (0.6, 0.6, 0.0), "hole")]


def _one_by_one(arm: RexArm, q: np.ndarray, targets: Sequence[ToolTarget]
                ) -> tuple[str, object, object, object, int]:
    """(kind, q_end bytes or failing target, min clearance, pair, samples), target by target."""
    checker = ClearanceChecker(arm, "primary", OBSTACLES, FREE, SITE)
    step_m = max(MIN_STEP_M, min([0.05, *[b.tolerance_m for b in OBSTACLES if b.tolerance_m]]))
    worst = ClearanceReport(np.inf, ("", ""), None)
    samples = 0
    for i, target in enumerate(targets):
        way = reach_target(arm, "primary", checker, q, target, step_m, True)
        if way.q_next is None:
            return "unreachable", i, None, None, samples
        if not way.ok:
            way = next((alt for v in variants(arm, target)
                        if (alt := reach_target(arm, "primary", checker, q, v, step_m, True,
                                          end_clear=True)).ok), way)
        if not way.report.ok:
            return "clearance", i, None, None, samples
        if way.report.min_clearance_m < worst.min_clearance_m:
            worst = way.report
        samples += len(way.tags)
        assert way.q_next is not None
        q = way.q_next
    return "plan", q.tobytes(), worst.min_clearance_m, worst.closest_pair, samples


SEEDS = range(16)


def _targets(seed: int) -> list[ToolTarget]:
    """2-5 targets: into the hole (near its walls), above the ground, or now and then in soil."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(int(rng.integers(2, 6))):
        kind = rng.random()
        if kind < 0.12:  # under the ground beside the hole: the arm would be in soil
            p = (rng.uniform(0.7, 1.4), rng.uniform(0.05, 1.45), rng.uniform(-0.9, -0.3))
        elif kind < 0.6:
            p = (rng.uniform(0.22, 0.58), rng.uniform(0.22, 0.58), rng.uniform(-0.58, 0.1))
        else:
            p = (rng.uniform(0.05, 1.45), rng.uniform(0.05, 1.45), rng.uniform(0.02, 0.4))
        out.append(ToolTarget((float(p[0]), float(p[1]), float(p[2])), DOWN,
                              axis_tolerance_rad=float(rng.choice([0.0, 0.05]))))
    return out


# Detours: from above the ground beyond the cable straight down into the hole goes through soil;
# the leg is refused part-way (nearer the cable than anything before) and the detour plans.
DETOURS = [[ToolTarget((x, y, 0.1), DOWN), ToolTarget((0.4, 0.4, -0.5), DOWN),
            ToolTarget((0.3, 0.5, -0.55), DOWN)]
           for x, y in ((1.2, 0.4), (1.0, 0.2), (1.3, 0.8), (0.95, 0.5))]


@pytest.mark.parametrize("targets", DETOURS)
def test_a_detoured_target_after_kept_legs_plans_as_alone(arm: RexArm,
                                                          targets: list[ToolTarget]) -> None:
    """A leg refused inside the joint check, then detoured: the same plan as target by target.

    The refused leg's samples come closer to the cable than the kept legs; they must not count.
    """
    want = _one_by_one(arm, arm.q_stow, targets)
    got = plan_motion(arm, "primary", arm.q_stow, targets, OBSTACLES, FREE, SITE)
    assert isinstance(got, MotionPlan), got
    assert want == ("plan", got.q_end.tobytes(), got.min_clearance_m, got.closest_pair,
                    got.samples)


@pytest.mark.parametrize("seed", SEEDS)
def test_a_plan_is_the_one_target_by_target_planning_makes(arm: RexArm, seed: int) -> None:
    """Same end configuration (bytes), closest approach, pair and sample count, or failure."""
    targets = _targets(seed)
    want = _one_by_one(arm, arm.q_stow, targets)
    got = plan_motion(arm, "primary", arm.q_stow, targets, OBSTACLES, FREE, SITE)
    if isinstance(got, MotionFailure):
        assert (want[0], want[1]) == (got.reason, got.target_index)
    else:
        assert isinstance(got, MotionPlan)
        assert want == ("plan", got.q_end.tobytes(), got.min_clearance_m, got.closest_pair,
                        got.samples)


def test_the_sequences_above_plan_and_fail_after_kept_legs(arm: RexArm) -> None:
    """The sequences exercise whole plans and failures after some targets were kept."""
    outcomes = [_one_by_one(arm, arm.q_stow, _targets(seed)) for seed in SEEDS]
    assert sum(o[0] == "plan" for o in outcomes) >= 4
    assert any(o[0] != "plan" and o[1] != 0 for o in outcomes)


def test_a_refused_legs_samples_do_not_count_in_the_kept_legs_approach(arm: RexArm) -> None:
    """A leg refused part-way adds nothing to the approach of the legs kept before it.

    In the hole, a leg toward the cable meets the hole's wall and is refused; the approach kept
    is the first leg's alone, though the refused leg came nearer the cable.
    """
    checker = ClearanceChecker(arm, "primary", OBSTACLES, FREE, SITE)
    first = ToolTarget((0.3, 0.3, -0.3), DOWN)
    toward_cable = ToolTarget((0.75, 0.3, -0.55), DOWN)  # beyond the wall, over the cable
    ahead = straight_ahead(arm, "primary", checker, arm.q_stow, [first, toward_cable], 0.05)
    assert len(ahead.ends) == 1
    leg = leg_samples(arm, "primary", arm.q_stow, ahead.ends[0], 0.05)[1:]
    alone = checker.check_path(leg)
    assert ahead.approach == (alone.min_clearance_m, alone.closest_pair)
    assert ahead.samples == len(leg)
    refused = reach_target(arm, "primary", checker, ahead.ends[0], toward_cable, 0.05, False).q_next
    assert refused is not None
    both = checker.check_path(np.concatenate(
        [leg, leg_samples(arm, "primary", ahead.ends[0], refused, 0.05)[1:]]))
    assert both.violation is not None and both.min_clearance_m < alone.min_clearance_m
