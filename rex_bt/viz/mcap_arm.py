"""The arm for Foxglove: its joint frames, its joint states and its links as frame-locked shapes.

Frames follow Pinocchio's kinematic tree: each joint's frame is placed in its parent joint's
(`liMi`), the first in the site frame, so Foxglove's transform tree is the arm's. The links are
drawn once, each shape locked to its joint's frame (`GeometryObject.placement`), and move as the
frames do; only the mounted tool's shapes are in the scene.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt
import pinocchio as pin
from foxglove.messages import (
    CubePrimitive,
    CylinderPrimitive,
    FrameTransform,
    FrameTransforms,
    JointState,
    JointStates,
    Quaternion,
    SceneEntity,
    SpherePrimitive,
    Vector3,
)

from rex_bt.viz.mcap_scene import SITE_FRAME, color, pose, stamp
from rex_bt.viz.palette import rgba_to_int
from rex_bt.viz.robot_view import RobotView


def _quaternion(rotation: npt.NDArray[np.float64]) -> Quaternion:
    x, y, z, w = (float(v) for v in pin.Quaternion(rotation).coeffs())
    return Quaternion(x=x, y=y, z=z, w=w)


def _vector(v: npt.ArrayLike) -> Vector3:
    x, y, z = (float(c) for c in np.asarray(v, dtype=float))
    return Vector3(x=x, y=y, z=z)


class ArmFrames:
    """Frames, joint states, tool tip and link shapes of one arm (one FK per configuration)."""

    def __init__(self, arm: Any) -> None:
        self.view = RobotView(arm)
        model = self.view.model
        self.names = [str(n) for n in model.names]
        self.frames = [SITE_FRAME, *self.names[1:]]  # joint 0 (universe) is the site frame
        self.joints = [(self.names[j], int(model.joints[j].idx_q)) for j in range(1, model.njoints)
                       if model.joints[j].nq == 1]
        self._links = {node.geometry_id: node.link for node in self.view.nodes}

    def poses(self, q: npt.ArrayLike) -> dict[str, npt.NDArray[np.float64]]:
        """Every link shape's pose in the site frame at `q` (runs FK: call before `transforms`)."""
        return self.view.poses(q)

    def transforms(self, t_s: float) -> FrameTransforms:
        """The joint frames of the configuration last given to `poses`."""
        model, data = self.view.model, self.view.data
        out = []
        for j in range(1, model.njoints):
            placement = data.liMi[j]
            out.append(FrameTransform(
                timestamp=stamp(t_s), parent_frame_id=self.frames[model.parents[j]],
                child_frame_id=self.frames[j], translation=_vector(placement.translation),
                rotation=_quaternion(placement.rotation)))
        return FrameTransforms(transforms=out)

    def joint_states(self, q: npt.ArrayLike, t_s: float) -> JointStates:
        """The joint positions at `q` [rad; m for the telescope]."""
        values = np.asarray(q, dtype=float)
        return JointStates(timestamp=stamp(t_s), joints=[
            JointState(name=name, position=float(values[i])) for name, i in self.joints])

    def tip(self, poses: dict[str, npt.NDArray[np.float64]], tool: str) -> list[float] | None:
        """The tool's tip in the site frame [m], from `poses` (None for an unknown tool)."""
        links = self.view.tool_links.get(tool)
        if not links:
            return None
        matrix = poses.get(f"robot/{links[-1]}")
        return None if matrix is None else [float(v) for v in matrix[:3, 3]]

    def link_entities(self, tool: str | None, t_s: float) -> tuple[list[SceneEntity], list[str]]:
        """The shapes to show with `tool` mounted, and the ids of the other tools' shapes."""
        tools = {link: name for name, links in self.view.tool_links.items() for link in links}
        shown: list[SceneEntity] = []
        hidden: list[str] = []
        for gid, obj in enumerate(self.view.geometry_model.geometryObjects):
            link = self._links.get(gid)
            if link is None:
                continue
            entity_id = f"link/{obj.name}"
            if link in tools and tools[link] != tool:
                hidden.append(entity_id)
                continue
            shown.append(self._shape_entity(entity_id, obj, t_s))
        return shown, hidden

    def _shape_entity(self, entity_id: str, obj: Any, t_s: float) -> SceneEntity:
        placement = obj.placement
        at = pose(placement.translation, _quaternion(placement.rotation))
        rgb = color(rgba_to_int(obj.meshColor))
        geom, kind = obj.geometry, type(obj.geometry).__name__
        cubes, cylinders, spheres = [], [], []
        if kind == "Box":
            cubes.append(CubePrimitive(pose=at, size=_vector(2.0 * np.asarray(geom.halfSide)),
                                       color=rgb))
        elif kind == "Cylinder":  # Pinocchio's and Foxglove's cylinders both run along z
            d = 2.0 * geom.radius
            cylinders.append(CylinderPrimitive(pose=at, size=_vector([d, d, 2.0 * geom.halfLength]),
                                               bottom_scale=1.0, top_scale=1.0, color=rgb))
        elif kind == "Sphere":
            spheres.append(SpherePrimitive(pose=at, size=_vector([2.0 * geom.radius] * 3),
                                           color=rgb))
        return SceneEntity(timestamp=stamp(t_s), frame_id=self.frames[obj.parentJoint],
                           id=entity_id, frame_locked=True, cubes=cubes, cylinders=cylinders,
                           spheres=spheres)
