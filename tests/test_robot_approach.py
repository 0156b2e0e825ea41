"""Regression tests: passes of random campaign worlds that ended `unreachable` on a soil rule.

Each case is one plan_motion call as the supervisor made it (campaign --random 40 --seed 1,
improved rules), with its boxes and targets as literals. Two causes:

* An auger deep in a narrow hole next to its far wall: with the tool exactly plumb the telescope
  is at full extension and still ~22 deg off vertical, leaning over the far wall, so it enters
  that wall near the rim by 1-3 cm whatever the approach path. The down passes allow a few degrees
  off plumb (digging.PLUMB_TOLERANCE_RAD); 1-3 deg keeps the telescope in the hole.
* An air-knife slice narrower than the tool (the plunged lance working a 5 cm slice): band_centre
  put the lance at lo + width/2, at or beyond the slice's far side, so the shank cut the soil wall.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from robot_fixtures import DOWN, SITE, arm

from robot.clearance import Box, ClearanceChecker
from robot.ik import POSITION_TOL_M
from robot.model import RexArm
from robot.motion import MotionFailure, MotionPlan, ToolTarget, plan_motion
from robot.tools import secondary
from robot.tools.digging import PLUMB_TOLERANCE_RAD

__all__ = ["arm"]

# world_00015, primary, "origin corner": the second target of the bottom layer (the telescope was
# 1.7 cm into the wall at x = 0.456 near the rim, allowed 1 cm).
ORIGIN_CORNER = {
    "q": [0.434694, 0.340893, 2.297162, 1.150361, -0.385474, 4e-06, 0.0],
    "targets": [(0.1524, 0.9171594747880419, -1.411507962304774),
                (0.3034999523842159, 0.9171594747880419, -1.411507962304774)],
    "free": [Box((0.0, 0.764759474788042, -1.411507962304774), (0.4558999523842159, 1.4732, 0.0)),
             Box((0.0, 0.764759474788042, -1.411507962304774),
                 (0.4558999523842159, 1.0009063165253613, -1.2703571660742965), ":layer")],
    "obstacles": [
        Box((-0.1454859003374312, 0.2070338712941552, -1.309907962304774),
            (1.6294721326196961, 0.612359474788042, -1.0132025307998855), "target"),
        Box((0.6082999523842159, -0.0057426845722297615, -0.8300445935501476),
            (0.7543159523842158, 1.5884320856038843, -0.5943594179432024), "found_1"),
        Box((1.065880224396323, -0.03606676896521874, -0.3800691724075328),
            (1.2235301052721501, 1.5742145381559522, -0.22294188730429365), "found_2"),
    ],
}
# world_00005, primary, "far corner along y" (telescope 2.2 cm into the wall at x = 0.582).
FAR_CORNER = {
    "q": [0.429906, 0.370936, 2.263868, 1.146276, -0.322137, 6e-06, 0.0],
    "targets": [(0.2032, 1.064109225000642, -1.402979301239655),
                (0.42960928231227946, 1.064109225000642, -1.402979301239655)],
    "free": [Box((0.0508, 0.9117092250006421, -1.402979301239655),
                 (0.5820092823122794, 1.524, 0.0)),
             Box((0.0508, 0.9117092250006421, -1.402979301239655),
                 (0.5820092823122794, 1.1158061500004282, -1.2626813711156895), ":layer")],
    "obstacles": [],
}


@pytest.mark.parametrize("case", [ORIGIN_CORNER, FAR_CORNER], ids=["origin", "far"])
def test_a_deep_auger_pass_by_the_far_wall_plans_a_little_off_plumb(
    arm: RexArm, case: dict
) -> None:
    q0 = np.array(case["q"])
    args = (case["obstacles"], case["free"], SITE)
    plumb = [ToolTarget(p, DOWN) for p in case["targets"]]
    exact = plan_motion(arm, "primary", q0, plumb, *args)
    assert isinstance(exact, MotionFailure) and exact.pair == ("telescope", "soil")
    leaning = [ToolTarget(p, DOWN, PLUMB_TOLERANCE_RAD) for p in case["targets"]]
    r = plan_motion(arm, "primary", q0, leaning, *args)
    assert isinstance(r, MotionPlan), r.message
    axis = arm.tool_axis(r.q_end, "primary")
    tilt = math.degrees(math.acos(float(np.clip(-axis[2], -1.0, 1.0))))
    assert 0.5 < tilt <= math.degrees(PLUMB_TOLERANCE_RAD) + 1e-6
    tip = arm.tool_position(r.q_end, "primary")
    assert np.linalg.norm(tip - np.array(case["targets"][-1])) < POSITION_TOL_M
    # the end configuration really is in free space (rules as plan_motion checks them)
    checker = ClearanceChecker(arm, "primary", case["obstacles"], case["free"], SITE)
    assert checker.check(r.q_end).ok


# world_00023, secondary, "origin corner / SELP box 2": the lance plunged into a 5.5 cm slice
# y 0.5465-0.6016 along a trench that is already open on its -y side.
TRENCH = [
    Box((0.0, 0.0508, -0.1863995700377551), (1.524, 0.5465314558928621, 0.0)),
    Box((0.0, 0.05080000000000001, -1.2820104370685521),
        (1.524, 0.5465314558928621, -0.1863995700377551)),
    Box((0.0, 0.5465314558928621, -1.2820104370685521), (1.524, 0.6016293583418446, 0.0)),
]
SLICE = Box((0.0, 0.5465314558928621, -0.19723237493362356), (1.524, 0.6016293583418446, 0.0),
            "slice")
Q_SLICE = [-0.069276, 0.80187, 1.962997, 0.004125, 0.409667, -0.0, 0.0]


def test_a_plunged_lance_works_a_slice_narrower_than_itself(arm: RexArm) -> None:
    element = (0.1016, 0.1016, 0.1016)
    plans = secondary.plan_passes(SLICE, "down", element)
    assert len(plans) == 2
    y_mid = (SLICE.lo[1] + SLICE.hi[1]) / 2
    assert all(abs(t.position_m[1] - y_mid) < 1e-9 for p in plans for t in p.targets)
    q = np.array(Q_SLICE)
    for plan in plans:
        plumb = [ToolTarget(t.position_m, t.axis) for t in plan.targets]  # centred, no lean needed
        r = plan_motion(arm, "secondary", q, plumb, [], [*TRENCH, plan.swept], SITE)
        assert isinstance(r, MotionPlan), r.message
        q = r.q_end
