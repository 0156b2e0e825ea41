"""The REX arm: URDF -> Pinocchio model + collision geometry, placed on the truck in the site frame.

One URDF carries every registered tool as fixed children of the flange; `RexArm` treats only the
mounted tool's geometry as real (the others are in the rack), so a tool change is a name swap
plus the tool change time the world file gives. Joint order: slew, boom_lift, stick_fold,
telescope_extend, wrist_pitch, wrist_yaw, tool_roll.
"""

from __future__ import annotations

import threading
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path
from typing import Final

import numpy as np
import pinocchio as pin

from robot.arm_context import ArmContext
from robot.batch_fk import batch_fk, transforms
from robot.boxes import Lru
from robot.envelope import reach_envelope
from robot.errors import FrameNotFound, ShapeError, UnknownTool, UrdfError
from robot.tools.registry import LINKS, TOOLS

_HERE = Path(__file__).resolve().parent
# the repository's urdf/ (a checkout or an editable install), else the copy a wheel carries
URDF_PATH: Final = next(
    (p for p in (_HERE.parent / "urdf" / "rex_arm.urdf", _HERE / "urdf" / "rex_arm.urdf")
     if p.is_file()),
    _HERE.parent / "urdf" / "rex_arm.urdf",
)
# RexArm.load's built models by (URDF text, the placement's reprs: what the XML is given)
_BUILT: Final[Lru[tuple[bytes, str], tuple[pin.Model, pin.GeometryModel]]] = Lru(8)
_BUILT_LOCK: Final = threading.Lock()  # the console and Dask's threads may load arms at once
TOOL_NAMES: Final = tuple(TOOLS)  # every registered tool (robot.tools.registry)
HEADINGS: Final[dict[str, tuple[float, float, float]]] = {
    "down": (0.0, 0.0, -1.0),
    "+x": (1.0, 0.0, 0.0),
    "-x": (-1.0, 0.0, 0.0),
    "+y": (0.0, 1.0, 0.0),
    "-y": (0.0, -1.0, 0.0),
}
# Hydraulic arm: accelerations reach full speed in about 1 s, jerk in about 0.5 s more.
ACCEL_PER_VEL: Final = 1.0  # max acceleration = velocity limit * this [1/s]
JERK_PER_ACCEL: Final = 4.0  # max jerk = acceleration limit * this [1/s]
# Geometry of each tool: the shank (must stay in free space) and the cutting zone (may cut soil).
TOOL_LINKS: Final[dict[str, tuple[tuple[str, ...], tuple[str, ...]]]] = LINKS
ARM_LINKS: Final = (
    "turret",
    "boom",
    "stick",
    "telescope",
    "wrist_pitch_link",
    "wrist_yaw_link",
    "flange",
)
TRUCK_LINKS: Final = ("base_link", "tool_rack")


@dataclass(frozen=True)
class TruckPlacement:
    """The arm base frame in the site frame: position [m] and yaw about z [rad]."""

    x_m: float
    y_m: float
    yaw_rad: float

    def transform_base_to_site(self) -> pin.SE3:
        """Return the base frame's pose in the site frame (the base origin is on the ground).

        Returns:
            The `site_to_base` transform: a yaw about z and the placement's x, y.
        """
        c, s = np.cos(self.yaw_rad), np.sin(self.yaw_rad)
        rot = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        return pin.SE3(rot, np.array([self.x_m, self.y_m, 0.0]))


class RexArm:
    """The arm's one state object: model, data and geometry, loaded once; not thread-safe."""

    tool_names: tuple[str, ...] = TOOL_NAMES

    def __init__(
        self, model: pin.Model, collision_model: pin.GeometryModel, placement: TruckPlacement
    ):
        self.model = model
        self.data = model.createData()
        self.collision_model = collision_model
        self.collision_data = pin.GeometryData(collision_model)
        self.placement = placement
        self.q_lower: np.ndarray = model.lowerPositionLimit.copy()
        self.q_upper: np.ndarray = model.upperPositionLimit.copy()
        self.v_max: np.ndarray = model.velocityLimit.copy()
        self.a_max: np.ndarray = self.v_max * ACCEL_PER_VEL
        self.j_max: np.ndarray = self.a_max * JERK_PER_ACCEL
        self.joint_names: tuple[str, ...] = tuple(model.names[1:])
        self.revolute: np.ndarray = np.array(["telescope" not in n for n in self.joint_names])
        self.revolute_joints: np.ndarray = np.nonzero(self.revolute)[0]  # their indices in q
        self._frames = {f.name: i for i, f in enumerate(model.frames)}
        # Boom up, stick folded back: the tool hangs 1.1 m above ground at the front bumper.
        self.q_stow: np.ndarray = np.array([0.0, 1.35, 2.9, 0.0, 0.02, 0.0, 0.0])
        self.envelope = reach_envelope(model, float(self.q_upper[3]))
        self._fk = batch_fk(model)
        self.context = ArmContext()  # planning's memoised state for this arm
        self._tool_reach: dict[str, float] = {}

    @classmethod
    def load(cls, placement: TruckPlacement, urdf_path: Path | None = None) -> RexArm:
        """Parse the URDF with the truck at `placement` in the site frame.

        The built models are kept per (URDF text, placement), so a campaign worker parses and
        builds them once for all its runs; each arm gets copies, and data and context of its own.

        Args:
            placement: where the truck stands in the site frame.
            urdf_path: the URDF to read (None: the repository's `urdf/rex_arm.urdf`).

        Returns:
            A new arm with the model, collision model, data and planning context of its own.

        Raises:
            UrdfError: the URDF cannot be read or parsed, lacks the fixed joint `site_to_base`,
                pinocchio cannot build it, or it has a joint batched FK does not support.
        """
        path = urdf_path or URDF_PATH
        try:
            text = path.read_bytes()
        except OSError as err:
            raise UrdfError(f"cannot read URDF {path}: {err}") from err
        key = (text, repr((placement.x_m, placement.y_m, placement.yaw_rad)))  # -0.0 != 0.0
        with _BUILT_LOCK:
            built = _BUILT.get(key)
        if built is None:
            built = cls._build(path, text, placement)
            with _BUILT_LOCK:
                _BUILT.put(key, built)
        model, cmodel = built
        return cls(pin.Model(model), cmodel.copy(), placement)

    @staticmethod
    def _build(path: Path, text: bytes,
               placement: TruckPlacement) -> tuple[pin.Model, pin.GeometryModel]:
        """Build the model and collision model of URDF `text` with `site_to_base` at `placement`."""
        try:
            root = ET.fromstring(text)
        except ET.ParseError as err:
            raise UrdfError(f"cannot read URDF {path}: {err}") from err
        joint = root.find("joint[@name='site_to_base']")
        if joint is None:
            raise UrdfError(f"{path}: needs a fixed joint 'site_to_base' from link 'site'")
        origin = joint.find("origin")
        if origin is None:
            origin = ET.SubElement(joint, "origin")
        origin.set("xyz", f"{placement.x_m!r} {placement.y_m!r} 0")
        origin.set("rpy", f"0 0 {placement.yaw_rad!r}")
        xml = ET.tostring(root, encoding="unicode")
        try:
            model = pin.buildModelFromXML(xml)
            cmodel = pin.buildGeomFromUrdfString(model, xml, pin.GeometryType.COLLISION)
        except (RuntimeError, ValueError) as err:
            raise UrdfError(f"{path}: pinocchio could not build the model: {err}") from err
        return model, cmodel

    # ---- names --------------------------------------------------------------------------
    def frame_id(self, name: str) -> int:
        """Return the Pinocchio frame index of `name`, or FrameNotFound listing the valid names.

        Args:
            name: a frame of the model (a link, joint or `<tool>_tcp`).

        Returns:
            The frame's index in the Pinocchio model.

        Raises:
            FrameNotFound: the model has no frame `name`.
        """
        try:
            return self._frames[name]
        except KeyError:
            raise FrameNotFound(name, sorted(self._frames)) from None

    def check_tool(self, tool: str) -> str:
        """`tool` if it is one of tool_names, else UnknownTool.

        Args:
            tool: a tool name.

        Returns:
            `tool`, unchanged.

        Raises:
            UnknownTool: `tool` is not a registered tool.
        """
        if tool not in TOOL_NAMES:
            raise UnknownTool(tool, TOOL_NAMES)
        return tool

    def tcp_frame(self, tool: str) -> int:
        """Return the frame id of the tool's cutting point / sensor centre (local +z = axis).

        Args:
            tool: a registered tool name.

        Returns:
            The index of the frame `<tool>_tcp`.

        Raises:
            UnknownTool: `tool` is not a registered tool.
        """
        return self.frame_id(f"{self.check_tool(tool)}_tcp")

    def check_q(self, q: np.ndarray) -> np.ndarray:
        """`q` as a float array of length nq, or ShapeError.

        Args:
            q: a joint configuration [rad, m].

        Returns:
            `q` as a float array of shape (nq,).

        Raises:
            ShapeError: `q` does not have shape (nq,).
        """
        q = np.asarray(q, dtype=float)
        if q.shape != (self.model.nq,):
            raise ShapeError(
                f"{q.shape=} but the arm has nq={self.model.nq} ({', '.join(self.joint_names)})"
            )
        return q

    # ---- kinematics ---------------------------------------------------------------------
    def frame_pose_in_site(self, q: np.ndarray, frame: str | int) -> pin.SE3:
        """Pose of a frame in the site frame at configuration q.

        Args:
            q: the joint configuration [rad, m].
            frame: a frame name or index.

        Returns:
            A copy of the frame's placement in the site frame [m].

        Raises:
            FrameNotFound: no frame has the name `frame`.
            ShapeError: `q` does not have shape (nq,).
        """
        fid = self.frame_id(frame) if isinstance(frame, str) else frame
        pin.forwardKinematics(self.model, self.data, self.check_q(q))
        return pin.updateFramePlacement(self.model, self.data, fid).copy()

    def tool_position(self, q: np.ndarray, tool: str) -> np.ndarray:
        """Cutting point (or sensor centre) of `tool` in the site frame [m].

        Args:
            q: the joint configuration [rad, m].
            tool: a registered tool name.

        Returns:
            The point's site coordinates, shape (3,) [m].

        Raises:
            UnknownTool: `tool` is not a registered tool.
            ShapeError: `q` does not have shape (nq,).
        """
        return self.frame_pose_in_site(q, self.tcp_frame(tool)).translation.copy()

    def tool_axis(self, q: np.ndarray, tool: str) -> np.ndarray:
        """Return unit working direction of `tool` in the site frame.

        Args:
            q: the joint configuration [rad, m].
            tool: a registered tool name.

        Returns:
            The tool frame's local +z in site axes, shape (3,).

        Raises:
            UnknownTool: `tool` is not a registered tool.
            ShapeError: `q` does not have shape (nq,).
        """
        return self.frame_pose_in_site(q, self.tcp_frame(tool)).rotation[:, 2].copy()

    def frame_jacobian(self, q: np.ndarray, fid: int) -> np.ndarray:
        """6 x nv Jacobian [v; w] of a frame, in LOCAL_WORLD_ALIGNED (site axes).

        Args:
            q: the joint configuration [rad, m].
            fid: the frame's index.

        Returns:
            The frame's Jacobian, shape (6, nv): linear rows first, then angular.

        Raises:
            ShapeError: `q` does not have shape (nq,).
        """
        return pin.computeFrameJacobian(
            self.model, self.data, self.check_q(q), fid, pin.LOCAL_WORLD_ALIGNED
        )

    def update_geometry(self, q: np.ndarray) -> None:
        """Run FK and place every collision geometry (read collision_data.oMg afterwards).

        Args:
            q: the joint configuration [rad, m], shape (nq,) (not checked: the hot path).
        """
        pin.forwardKinematics(self.model, self.data, q)
        pin.updateGeometryPlacements(
            self.model, self.data, self.collision_model, self.collision_data
        )

    def joint_transforms_batch(self, qs: np.ndarray) -> np.ndarray:
        """Forward kinematics for many configurations at once, in numpy (`robot.batch_fk`).

        Agrees with pinocchio's oMi to rounding (~1e-14); use pinocchio where bit-exact
        placements matter.

        Args:
            qs: configurations, shape (N, nq) or anything that reshapes to it [rad, m].

        Returns:
            Every joint frame's placement in the site frame, shape (njoints, N, 4, 4), index 0 the
            universe.
        """
        return transforms(self._fk, self.model.nq, qs)

    def joint_placements_batch(self, qs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Batched FK as rotations (N, njoints, 3, 3) and translations (N, njoints, 3).

        The sample-major view of `joint_transforms_batch`, to the same rounding.

        Args:
            qs: configurations, shape (N, nq) [rad, m].

        Returns:
            Rotations, shape (N, njoints, 3, 3), and translations, shape (N, njoints, 3) [m].
        """
        placements = self.joint_transforms_batch(qs).swapaxes(0, 1)
        return placements[..., :3, :3], placements[..., :3, 3]

    def geometry_ids(self, links: tuple[str, ...]) -> list[int]:
        """Collision geometry indices of the given links, in the given order.

        Args:
            links: link names with a collision geometry (`<link>_0`).

        Returns:
            One geometry index per link (`ngeoms`, pinocchio's answer, for a link that has none).
        """
        return [self.collision_model.getGeometryId(f"{link}_0") for link in links]

    def tool_reach_from_wrist_m(self, tool: str) -> float:
        """Distance from the wrist-yaw joint to the tool's cutting point (straight tool) [m].

        Args:
            tool: a registered tool name.

        Returns:
            The distance [m], kept per tool after its first call.

        Raises:
            UnknownTool: `tool` is not a registered tool.
        """
        reach = self._tool_reach.get(tool)
        if reach is None:  # fixed per arm and tool; every IK solve asks
            tcp = self.model.frames[self.tcp_frame(tool)]
            tool_roll_to_tcp = np.linalg.norm(tcp.placement.translation)
            reach = self._tool_reach[tool] = float(
                tool_roll_to_tcp + np.linalg.norm(self.model.jointPlacements[7].translation)
            )
        return reach

    def within_envelope(
        self, position_in_site: np.ndarray, axis_in_site: np.ndarray, tool: str
    ) -> bool:
        """Return False when the target is certainly out of reach (`ReachEnvelope.holds`).

        Args:
            position_in_site: the target cutting point [m].
            axis_in_site: the target working direction (unit).
            tool: a registered tool name.

        Returns:
            True when the wrist point the target implies is inside the reach envelope.

        Raises:
            UnknownTool: `tool` is not a registered tool.
        """
        return self.envelope.holds(position_in_site, axis_in_site,
                                   self.tool_reach_from_wrist_m(tool))
