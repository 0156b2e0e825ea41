"""The truck and arm as meshcat nodes, from the URDF's visual geometry via Pinocchio.

Every visual `GeometryObject` becomes one node `robot/<link>`; its pose for a configuration is
`oMg` from `updateGeometryPlacements` (one FK per call). Meshcat's cylinders run along +y and
Pinocchio's along +z, so cylinder poses get a fixed rotation about x.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass

import meshcat.geometry as g
import numpy as np
import numpy.typing as npt
import pinocchio as pin

from rex_bt.viz.palette import rgba_to_int
from robot.model import TOOL_LINKS, URDF_PATH, RexArm, TruckPlacement

Matrix = npt.NDArray[np.float64]
_Y_TO_Z: Matrix = np.array(
    [[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, -1.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0]]
)


@dataclass(frozen=True)
class RobotNode:
    """One drawn part: meshcat path, geometry, colour, and where it sits in the GeometryModel."""

    path: str
    link: str
    geometry: g.Geometry
    color: int
    geometry_id: int
    correction: Matrix  # shape frame -> meshcat object frame


def visual_model(arm: RexArm) -> pin.GeometryModel:
    """The URDF's visual geometry with the truck where `arm` was placed (collision as fallback)."""
    try:
        root = ET.parse(URDF_PATH).getroot()
        joint = root.find("joint[@name='site_to_base']")
        origin = joint.find("origin") if joint is not None else None
        if origin is None:
            return arm.collision_model
        p = arm.placement
        origin.set("xyz", f"{p.x_m!r} {p.y_m!r} 0")
        origin.set("rpy", f"0 0 {p.yaw_rad!r}")
        xml = ET.tostring(root, encoding="unicode")
        return pin.buildGeomFromUrdfString(arm.model, xml, pin.GeometryType.VISUAL)
    except (OSError, ET.ParseError, RuntimeError, ValueError):
        return arm.collision_model


def _shape(obj: pin.GeometryObject) -> tuple[g.Geometry, Matrix] | None:
    geom = obj.geometry
    name = type(geom).__name__
    if name == "Box":
        return g.Box((2.0 * np.asarray(geom.halfSide)).tolist()), np.eye(4)
    if name == "Cylinder":
        return g.Cylinder(2.0 * geom.halfLength, geom.radius), _Y_TO_Z
    if name == "Sphere":
        return g.Sphere(geom.radius), np.eye(4)
    return None  # meshes are not used by the REX URDF


class RobotView:
    """Nodes and poses of the truck and arm; `poses(q)` runs FK once for all of them."""

    def __init__(self, arm: RexArm, root: str = "robot") -> None:
        self.model = arm.model
        self.data = arm.model.createData()
        self.geometry_model = visual_model(arm)
        self.geometry_data = pin.GeometryData(self.geometry_model)
        self.nodes: list[RobotNode] = []
        for gid, obj in enumerate(self.geometry_model.geometryObjects):
            shape = _shape(obj)
            if shape is None:
                continue
            link = obj.name.rsplit("_", 1)[0]
            self.nodes.append(RobotNode(f"{root}/{link}", link, shape[0],
                                        rgba_to_int(obj.meshColor), gid, shape[1]))
        self.tool_links = {tool: shank + cutter for tool, (shank, cutter) in TOOL_LINKS.items()}
        placement = getattr(arm, "placement", None)
        self._built_at = (np.eye(4) if placement is None
                          else placement.transform_base_to_site().homogeneous)
        self.shift: Matrix = np.eye(4)  # the base's move since the model was built (issue 24)

    def move_base(self, x_m: float, y_m: float, yaw_rad: float) -> None:
        """The truck re-parked: every node follows its base to (x, y, yaw) in the site frame."""
        to = TruckPlacement(x_m, y_m, yaw_rad).transform_base_to_site().homogeneous
        self.shift = to @ np.linalg.inv(self._built_at)

    def poses(self, q: npt.ArrayLike) -> dict[str, Matrix]:
        """Pose in the site frame of every node at configuration `q`."""
        pin.forwardKinematics(self.model, self.data, np.asarray(q, dtype=float))
        pin.updateGeometryPlacements(self.model, self.data, self.geometry_model,
                                     self.geometry_data)
        placements = self.geometry_data.oMg
        return {n.path: self.shift @ placements[n.geometry_id].homogeneous @ n.correction
                for n in self.nodes}

    def tool_visibility(self, tool: str | None) -> dict[str, bool]:
        """Which tool nodes show when `tool` is mounted (the others sit in the rack, unseen)."""
        shown: dict[str, bool] = {}
        for name, links in self.tool_links.items():
            for node in self.nodes:
                if node.link in links:
                    shown[node.path] = name == tool
        return shown
