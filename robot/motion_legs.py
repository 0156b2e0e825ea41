"""Checked joint legs to tool targets: the straight legs ahead as one path, one target's way.

`robot.motion` chains targets into one plan; this module checks the legs between them. Each leg
is a straight line in joint space, sampled so that no arm point moves more than a step between
two samples (`robot.leg_sampling`), and all of a path's samples are checked in one call.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from robot.clearance import Approach, ClearanceChecker, ClearanceReport
from robot.leg_sampling import leg_samples
from robot.model import RexArm
from robot.motion_ways import ToolTarget, detour, solve_target
from robot.spacing import even_steps


@dataclass(frozen=True, eq=False)
class Way:
    """One target's IK answer and the checked legs there (q_next None: IK failed, `why`)."""

    q_next: np.ndarray | None
    why: str
    report: ClearanceReport
    tags: list[tuple[int, float]]  # each sample's (leg, fraction)
    legs: list[np.ndarray]

    @property
    def ok(self) -> bool:
        """IK converged and the way there keeps every clearance rule."""
        return self.q_next is not None and self.report.ok


def reach_target(
    arm: RexArm,
    tool: str,
    checker: ClearanceChecker,
    q: np.ndarray,
    target: ToolTarget,
    step_m: float,
    allow_detour: bool,
    end_clear: bool = False,
) -> Way:
    """IK for one target and a checked way there (straight, else the detour).

    With `end_clear`, a target whose configuration already breaks a rule is given up at once
    (no way there can be clear): how the tilted and slid variants are tried.

    Args:
        arm: the arm model.
        tool: the mounted tool, whose geometry is checked.
        checker: the clearance rules of the motion.
        q: the configuration the way starts from [rad, m].
        target: the tool pose to reach.
        step_m: the largest displacement of any arm point between samples [m].
        allow_detour: when the straight leg breaks a rule, try lifting the tool over.
        end_clear: check the target's configuration alone first.

    Returns:
        The IK answer (None and `why` when IK failed), the clearance report of the way
        there, each sample's (leg, fraction) and the legs' waypoints from q.
    """
    q_next, why = solve_target(arm, tool, target, q)
    if why:
        return Way(None, why, ClearanceReport(np.inf, ("", ""), None), [], [])
    if end_clear:
        end = checker.check(q_next)
        if not end.ok:
            return Way(q_next, "", end, [], [])
    legs = [q, q_next]
    rep, leg_qs = check_legs(arm, tool, checker, legs, step_m)
    if not rep.ok and allow_detour:
        around = detour(arm, tool, q, target, q_next)
        if around is not None:
            rep2, leg_qs2 = check_legs(arm, tool, checker, [q, *around], step_m)
            if rep2.ok:
                rep, leg_qs, legs = rep2, leg_qs2, [q, *around]
    return Way(q_next, "", rep, leg_qs, legs)


@dataclass(frozen=True, eq=False)
class Ahead:
    """Targets reached in turn by straight legs that keep every rule, checked as one path."""

    ends: list[np.ndarray]  # q at each of them
    samples: int  # configurations checked on the way
    approach: Approach  # the closest approach to a buried box over those legs


def straight_ahead(
    arm: RexArm,
    tool: str,
    checker: ClearanceChecker,
    q: np.ndarray,
    targets: Sequence[ToolTarget],
    step_m: float,
) -> Ahead:
    """The leading targets whose straight legs from q keep every rule, found with one check.

    IK runs target by target, each from the last answer, until one fails; their straight legs
    are checked together and kept up to the first that breaks a rule. Each kept leg has the
    answer `reach_target` gives it alone (`ClearanceChecker.check_in_turn`), so the plan is
    the one target-by-target planning makes, with one culling pass instead of one per target.

    Args:
        arm: the arm model.
        tool: the mounted tool, whose geometry is checked.
        checker: the clearance rules of the motion.
        q: the configuration the first leg starts from [rad, m].
        targets: the tool poses still to reach, in order.
        step_m: the largest displacement of any arm point between samples [m].

    Returns:
        The configurations of the leading targets so reached (none when the first target's
        IK or straight leg fails), the samples checked on their legs and the closest approach.
    """
    ends: list[np.ndarray] = []
    legs: list[np.ndarray] = []
    q_at = q
    for target in targets:
        q_next, why = solve_target(arm, tool, target, q_at)
        if why:
            break
        legs.append(leg_samples(arm, tool, q_at, q_next, step_m)[1:])
        ends.append(q_next)
        q_at = q_next
    if not ends:
        return Ahead([], 0, (np.inf, ("", "")))
    kept, rep = checker.check_in_turn(legs)
    if kept == 0:
        return Ahead([], 0, (np.inf, ("", "")))
    return Ahead(ends[:kept], sum(len(leg) for leg in legs[:kept]), rep.at_marks[kept - 1])


def check_legs(
    arm: RexArm, tool: str, checker: ClearanceChecker, legs: list[np.ndarray], step_m: float
) -> tuple[ClearanceReport, list[tuple[int, float]]]:
    """Sample the straight joint legs and check them all in one path; each sample's (leg, fraction).

    A leg's first sample is its start (the previous leg's end), so it is left out.

    Args:
        arm: the arm model.
        tool: the mounted tool, whose geometry is checked.
        checker: the clearance rules of the motion.
        legs: the waypoints, two or more configurations [rad, m].
        step_m: the largest displacement of any arm point between samples [m].

    Returns:
        The clearance report of all the samples as one path, and each sample's (leg index,
        fraction along that leg).
    """
    tags: list[tuple[int, float]] = []
    samples: list[np.ndarray] = []
    for k in range(len(legs) - 1):
        qs = leg_samples(arm, tool, legs[k], legs[k + 1], step_m)
        fracs = even_steps(0.0, 1.0, len(qs))
        tags += [(k, f) for f in fracs[1:].tolist()]
        samples.append(qs[1:])
    rep = checker.check_path(np.concatenate(samples))
    return rep, tags
