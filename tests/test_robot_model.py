"""Tests for robot.model: URDF loading, placement, FK and Jacobians."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from robot_fixtures import arm

from robot.errors import FrameNotFound, UnknownTool, UrdfError
from robot.model import ARM_LINKS, TOOL_LINKS, TRUCK_LINKS, RexArm, TruckPlacement

__all__ = ["arm"]


def test_every_link_has_primitive_collision_geometry(arm: RexArm) -> None:
    """Every link of the URDF with a body has exactly one box or cylinder collision geometry."""
    names = {g.name for g in arm.collision_model.geometryObjects}
    links = set(ARM_LINKS + TRUCK_LINKS) | {
        n for pair in TOOL_LINKS.values() for ls in pair for n in ls
    }
    assert {f"{link}_0" for link in links} <= names
    for g in arm.collision_model.geometryObjects:
        assert type(g.geometry).__name__ in {"Box", "Cylinder"}
    assert arm.model.nq == 7
    assert np.all(arm.model.effortLimit > 1000.0)  # hydraulic arm, not a desktop robot
    assert np.all(arm.q_lower <= arm.q_stow) and np.all(arm.q_stow <= arm.q_upper)


def test_placement_moves_the_base_in_the_site_frame() -> None:
    """Loading with a placement puts the slew axis at (x, y) and rotates the arm by yaw."""
    placed = RexArm.load(TruckPlacement(1.0, 2.0, np.pi / 2))
    q = np.zeros(7)
    tip = placed.tool_position(q, "primary")
    slew = placed.model.jointPlacements[1].translation
    assert slew[:2] == pytest.approx([1.0, 2.0])
    assert tip[0] == pytest.approx(1.0, abs=1e-9) and tip[1] > 2.0 + 4.0  # arm points along +y


def test_stow_is_above_ground(arm: RexArm) -> None:
    """In q_stow every collision geometry of every tool is above the ground."""
    arm.update_geometry(arm.q_stow)
    for g, obj in enumerate(arm.collision_model.geometryObjects):
        assert arm.collision_data.oMg[g].translation[2] > 0.3, obj.name


def test_frame_jacobian_matches_finite_differences(arm: RexArm) -> None:
    """The LOCAL_WORLD_ALIGNED Jacobian of each tool frame matches central differences of FK."""
    rng = np.random.default_rng(3)
    for tool in arm.tool_names:
        fid = arm.tcp_frame(tool)
        for _ in range(5):
            q = rng.uniform(arm.q_lower, arm.q_upper)
            jac = arm.frame_jacobian(q, fid)
            h = 1e-6
            num = np.zeros((6, 7))
            for j in range(7):
                dq = np.zeros(7)
                dq[j] = h
                m_plus, m_minus = (
                    arm.frame_pose_in_site(q + dq, fid),
                    arm.frame_pose_in_site(q - dq, fid),
                )
                num[:3, j] = (m_plus.translation - m_minus.translation) / (2 * h)
                num[3:, j] = pin.log3(m_plus.rotation @ m_minus.rotation.T) / (2 * h)
            np.testing.assert_allclose(jac, num, atol=1e-5)


def test_errors_name_the_valid_choices(arm: RexArm) -> None:
    """Unknown frames and tools raise our errors, listing what is valid."""
    with pytest.raises(FrameNotFound, match="primary_tcp"):
        arm.frame_id("nozzle")
    with pytest.raises(UnknownTool, match="scanner, primary, secondary"):
        arm.tool_position(arm.q_stow, "bucket")
    with pytest.raises(UrdfError, match="cannot read URDF"):
        RexArm.load(TruckPlacement(0, 0, 0), urdf_path=__import__("pathlib").Path("/nope.urdf"))


@pytest.mark.parametrize("placement", [TruckPlacement(-0.9, 0.762, 0.0),
                                       TruckPlacement(37.5, -12.25, 2.6)])
def test_batched_fk_matches_pinocchio(placement: TruckPlacement) -> None:
    """Batched FK gives pinocchio's oMi for every joint, far inside the culling margin.

    Clearance culls with AABBs grown by 1e-9 m from these placements, so their error must stay
    orders of magnitude below that, over the joint range and beyond it, far from the origin.
    """
    arm = RexArm.load(placement)
    rng = np.random.default_rng(5)
    qs = rng.uniform(arm.q_lower - 1.0, arm.q_upper + 1.0, size=(600, 7))
    placements = arm.joint_transforms_batch(qs)
    rots, trans = arm.joint_placements_batch(qs[:40])
    assert placements.shape == (arm.model.njoints, 600, 4, 4)
    for k, q in enumerate(qs):
        pin.forwardKinematics(arm.model, arm.data, q)
        for i in range(arm.model.njoints):
            exact = arm.data.oMi[i].homogeneous
            np.testing.assert_allclose(placements[i, k], exact, rtol=0, atol=1e-12)
            if k < 40:
                np.testing.assert_array_equal(rots[k, i], placements[i, k, :3, :3])
                np.testing.assert_array_equal(trans[k, i], placements[i, k, :3, 3])
    assert arm.joint_transforms_batch(qs[:0]).shape == (arm.model.njoints, 0, 4, 4)


