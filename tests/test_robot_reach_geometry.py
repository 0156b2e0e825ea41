"""Tests for robot.reach_geometry: the closed form agrees with full IK on sampled cells."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from robot_fixtures import PLACEMENT, arm

from robot.clearance import Box
from robot.ik import AXIS_TOL_RAD, POSITION_TOL_M, ToolIk
from robot.model import HEADINGS, URDF_PATH, RexArm
from robot.reach import reach_share
from robot.reach_geometry import ArmChain, Reach, classify, tool_is_on_roll_axis

__all__ = ["arm"]
# A box around the truck wider than the arm's reach, so every verdict occurs.
AROUND = Box((-4.0, -3.0, -3.0), (4.0, 4.0, 3.0), "around")
# Three rows of the paper site's 4 in grid about the truck's centre line, where both missed areas
# of the paper site's reach table lie.
CENTRE_ROWS = Box((0.0, 0.6096, -1.524), (1.524, 0.9144, 0.0), "centre rows")
CASES = [("scanner", "down"), ("primary", "+x"), ("primary", "-y"), ("secondary", "+x"),
         ("secondary", "-x"), ("secondary", "down")]


def _sample(n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return rng.uniform(AROUND.lo, AROUND.hi, size=(n, 3))


def test_the_rex_arm_has_the_chain_the_closed_form_needs(arm: RexArm) -> None:
    """The REX arm's chain is read, with the URDF's boom and stick lengths, and every tool fits."""
    chain = ArmChain.of_arm(arm)
    assert chain is not None
    assert (chain.boom_m, chain.stick_fixed_m, chain.wrist_m) == pytest.approx((2.2, 1.5, 0.12))
    assert all(tool_is_on_roll_axis(arm, tool) for tool in arm.tool_names)


@pytest.mark.parametrize(("tool", "heading"), CASES)
def test_a_reached_verdict_comes_with_a_configuration_pinocchio_confirms(
        arm: RexArm, tool: str, heading: str) -> None:
    """Every REACHED target's configuration is within the limits and meets it by pinocchio's FK."""
    chain = ArmChain.of_arm(arm)
    assert chain is not None
    axis = np.array(HEADINGS[heading])
    points = _sample(400, 1)
    verdict, qs = classify(arm, chain, tool, points, axis)
    reached = np.flatnonzero(verdict == Reach.REACHED)
    assert 20 < len(reached) < len(points)  # the sample straddles the boundary
    for k in reached:
        q = qs[k]
        assert np.all(q >= arm.q_lower) and np.all(q <= arm.q_upper)
        assert np.linalg.norm(arm.tool_position(q, tool) - points[k]) < POSITION_TOL_M
        assert np.arccos(min(1.0, float(arm.tool_axis(q, tool) @ axis))) < AXIS_TOL_RAD


@pytest.mark.parametrize(("tool", "heading"), CASES)
def test_closed_form_agrees_with_full_ik_on_sampled_cells(
        arm: RexArm, tool: str, heading: str) -> None:
    """No target IK reaches is called MISSED, and IK with many restarts reaches no MISSED one.

    Where IK (seeded from stow, the analytic seed and restarts) converges the closed form says
    REACHED or UNDECIDED; on the MISSED targets sampled, a stronger IK fails too.
    """
    chain = ArmChain.of_arm(arm)
    assert chain is not None
    axis = np.array(HEADINGS[heading])
    points = _sample(150, 2)
    verdict, _ = classify(arm, chain, tool, points, axis)
    ik = ToolIk(arm, max_iterations=40, restarts=1)
    strong = ToolIk(arm, max_iterations=80, restarts=6, seed=3)
    converged = np.array([ik.solve(tool, p, axis, arm.q_stow).converged for p in points])
    assert converged.sum() > 10 and (verdict == Reach.MISSED).sum() > 10
    assert not np.any(converged & (verdict == Reach.MISSED))
    agree = np.mean(converged == (verdict == Reach.REACHED))
    assert agree > 0.9, f"closed form and IK agree on only {agree:.0%} of the sample"
    for p in points[verdict == Reach.MISSED][:12]:
        assert not strong.solve(tool, p, axis, arm.q_stow).converged, p


@pytest.mark.parametrize(("tool", "heading"), [("primary", "+x"), ("secondary", "-x")])
def test_reach_share_matches_the_full_ik_grid_or_reaches_more(
        arm: RexArm, tool: str, heading: str) -> None:
    """The fast grid misses no cell the full IK grid reaches, band by band."""
    fast = reach_share(arm, CENTRE_ROWS, tool, heading, resolution_m=0.1016)
    full = reach_share(arm, CENTRE_ROWS, tool, heading, resolution_m=0.1016, full_ik=True)
    assert fast.cells == full.cells and len(fast.bands) == len(full.bands)
    assert fast.share < 1.0  # these headings do miss part of the site
    for f, g in zip(fast.bands, full.bands, strict=True):
        assert (f.z_lo_m, f.z_hi_m) == (g.z_lo_m, g.z_hi_m)
        assert g.share <= f.share <= g.share + 0.05


@pytest.mark.parametrize(("tool", "heading"), CASES)
def test_targets_just_beyond_the_boundary_are_never_called_missed(
        arm: RexArm, tool: str, heading: str) -> None:
    """0.2 mm past the reach boundary the IK may still converge: such a target is not MISSED.

    The boundary is found by bisection between a REACHED and a MISSED target of a sample.
    """
    chain = ArmChain.of_arm(arm)
    assert chain is not None
    axis = np.array(HEADINGS[heading])
    ik = ToolIk(arm, max_iterations=40, restarts=1)

    def verdict_q(p: np.ndarray) -> tuple[int, np.ndarray]:
        verdict, qs = classify(arm, chain, tool, p[None], axis)
        return int(verdict[0]), qs[0]

    points = _sample(400, 4)
    verdict, _ = classify(arm, chain, tool, points, axis)
    pairs = zip(points[verdict == Reach.REACHED][:10], points[verdict == Reach.MISSED][:10],
                strict=False)
    checked = 0
    for inside, outside in pairs:
        lo, hi = 0.0, 1.0  # fractions of the way from inside to outside: lo REACHED, hi not
        for _ in range(40):
            mid = (lo + hi) / 2.0
            if verdict_q(inside + mid * (outside - inside))[0] == Reach.REACHED:
                lo = mid
            else:
                hi = mid
        edge = inside + lo * (outside - inside)
        beyond = edge + 2e-4 * (outside - inside) / np.linalg.norm(outside - inside)
        if ik.solve(tool, beyond, axis, verdict_q(edge)[1]).converged:
            checked += 1
            assert verdict_q(beyond)[0] != Reach.MISSED, beyond
    assert checked >= 3  # the IK does accept targets just past the exact boundary


def test_another_chain_falls_back_to_ik_at_every_cell(tmp_path: Path) -> None:
    """With the wrist yaw turned into a second pitch the closed form declines, and reach is IK's."""
    urdf = URDF_PATH.read_text().replace(
        '<joint name="wrist_yaw" type="revolute"><parent link="wrist_pitch_link"/><child '
        'link="wrist_yaw_link"/><origin xyz="0.12 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>',
        '<joint name="wrist_yaw" type="revolute"><parent link="wrist_pitch_link"/><child '
        'link="wrist_yaw_link"/><origin xyz="0.12 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>')
    assert urdf != URDF_PATH.read_text()
    (tmp_path / "other.urdf").write_text(urdf)
    other = RexArm.load(PLACEMENT, tmp_path / "other.urdf")
    assert ArmChain.of_arm(other) is None
    box = Box((0.0, 0.0, -1.5), (1.5, 1.5, 0.0), "coarse")
    fast = reach_share(other, box, "primary", "+x", resolution_m=0.5)
    assert fast == reach_share(other, box, "primary", "+x", resolution_m=0.5, full_ik=True)
