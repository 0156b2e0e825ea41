"""Planning's memoised state lives on each arm's context: none shared, and no answer changes."""

from __future__ import annotations

import numpy as np

from robot.clearance import Box, ClearanceChecker
from robot.model import RexArm, TruckPlacement
from robot.motion import MotionPlan, ToolTarget, plan_motion
from robot.motion_ways import ik_for

SITE = Box((0.0, 0.0, -2.0), (4.0, 3.0, 0.0), "site")
PLACEMENT = TruckPlacement(-2.5, 1.5, 0.0)


def _plan(arm: RexArm) -> MotionPlan:
    free = [Box((1.0, 1.0, -0.4), (2.0, 2.0, 0.0))]
    pipe = Box((0.5, 0.5, -1.4), (3.5, 0.7, -1.2), "pipe", 0.3)
    plan = plan_motion(arm, "primary", arm.q_stow, [ToolTarget((1.5, 1.5, -0.2), (0, 0, -1))],
                       [pipe], free, SITE)
    assert isinstance(plan, MotionPlan)
    return plan


def test_caches_are_per_arm() -> None:
    """Two arms have their own IK solver, tool geometry and soil; one arm reuses its own."""
    a, b = RexArm.load(PLACEMENT), RexArm.load(PLACEMENT)
    assert ik_for(a) is ik_for(a) and ik_for(a) is not ik_for(b)
    ClearanceChecker(a, "primary", [], [], SITE)
    made = {arm: {type(v).__name__ for v in arm.context._made.values()} for arm in (a, b)}
    assert "_ToolGeometries" in made[a] and "_ToolGeometries" not in made[b]
    assert (SITE, ()) in a.context.soil and (SITE, ()) not in b.context.soil


def test_a_warm_context_plans_what_a_fresh_one_does() -> None:
    """The same plan, bit for bit, from an arm with warm caches and from a new arm."""
    warm = RexArm.load(PLACEMENT)
    _plan(warm)
    again, fresh = _plan(warm), _plan(RexArm.load(PLACEMENT))
    assert np.array_equal(again.q_end, fresh.q_end)
    assert again.duration_s == fresh.duration_s and again.samples == fresh.samples
    assert again.min_clearance_m == fresh.min_clearance_m
