"""The supervisor's handle on the machine: the mounted tool, the arm's state, timed motions.

It turns a command volume into the tool's passes (the tool's local planner in `robot.tools`), each
pass into a checked, timed trajectory (`robot.motion`), and adds the tool's working time. It keeps
the arm's configuration between commands so that every motion starts where the last one ended.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np

from rex_bt.interface import TimedMotion, WorkPass
from rex_bt.world.geometry import Cuboid
from rex_bt.world.scenario_types import SiteSpec
from robot.clearance import Box
from robot.model import RexArm, TruckPlacement
from robot.motion import MotionFailure, MotionPlan, ToolTarget, limits_of, plan_motion
from robot.tools import primary, scanner, secondary
from robot.tools.passes import PassPlan
from robot.trajectory import plan_segments

_PLANNERS = {"scanner": scanner, "primary": primary, "secondary": secondary}
MOTION_SAMPLES_PER_S = 2.0  # how densely motions are recorded for a viewer [1/s]
STOW_LIFT_Z_M = 0.3  # the tool rises to this height above the ground before stowing [m]


@dataclass(frozen=True)
class Prepared:
    """A command made executable: its timed passes and the motions that carry them out."""

    passes: tuple[WorkPass, ...]
    motions: tuple[TimedMotion, ...]
    duration_s: float
    min_clearance_m: float
    worked_heading: str  # the tool's own heading (the air knife may plunge instead)
    q_end: np.ndarray


@dataclass(frozen=True)
class Unworkable:
    """The machine cannot do this command; `reason` says why (unreachable, clearance, limit)."""

    reason: str
    message: str


def to_box(c: Cuboid, name: str = "", tolerance_m: float = 0.0) -> Box:
    """A supervisor cuboid as the machine layer's plain box."""
    return Box(c.lo, c.hi, name, tolerance_m)


def to_cuboid(b: Box) -> Cuboid:
    """A machine box as a supervisor cuboid."""
    return Cuboid(tuple(map(float, b.lo)), tuple(map(float, b.hi)))  # type: ignore[arg-type]


class Machine:
    """The arm on its truck, with one tool mounted at a time."""

    blend_waypoints = False  # a class default, for machines saved before the option existed

    def __init__(
        self, scenario: SiteSpec, arm: RexArm | None = None, blend_waypoints: bool = False
    ) -> None:
        t = scenario.truck
        self.arm = arm or RexArm.load(TruckPlacement(t.x_m, t.y_m, t.yaw_rad))
        self.site_box = to_box(scenario.site.bounds, "site")
        self.tool_change_s = scenario.tools.tool_change_s
        self.sweep_speed_m_s = scenario.tools.scanner.sweep_speed_m_s
        self.rates = {"primary": scenario.tools.primary.rate_m3_s,
                      "secondary": scenario.tools.secondary.rate_m3_s}
        self.q = np.array(self.arm.q_stow, dtype=float)
        self.blend_waypoints = blend_waypoints  # passes go through their waypoints moving
        self.tool: str | None = None
        self.tool_changes = 0
        self.free_space: list[Box] = []  # the excavated space at the last command
        self._no_fit: set[tuple[str, str, tuple[Cuboid, ...]]] = set()  # pockets too small

    def mount(self, tool: str) -> tuple[float, TimedMotion | None]:
        """Change to `tool` at the rack (stowing first) if it is not mounted; time [s], motion."""
        if self.tool == tool:
            return 0.0, None
        stowing = self.stow()
        first = self.tool is None
        self.tool = tool
        if not first:
            self.tool_changes += 1  # fetching the first tool from the rack is not a change
        moving_s = stowing.duration_s if stowing is not None else 0.0
        return moving_s + self.tool_change_s, stowing

    def prepare(
        self,
        tool: str,
        volume: Cuboid,
        heading: str,
        element_m: tuple[float, float, float],
        obstacles: Sequence[tuple[str, Cuboid, float]],
        free_space: Sequence[Cuboid],
        lean_axis: tuple[float, float, float] | None = None,
    ) -> Prepared | Unworkable:
        """Passes from the tool's local planner, each timed by a checked trajectory plus cutting.

        `lean_axis` (a fallback's) holds the tool at that axis instead of the heading's at every
        target, its cutting points unchanged.

        The air knife's own local knowledge: when a horizontal lance does not fit the pocket it
        advances from (the straight lance needs its length behind the nozzle), it works the same
        face slice by slice along the heading with the lance plunged down instead.
        """
        planner = _PLANNERS[tool]
        boxes = [to_box(c, n, tol) for n, c, tol in obstacles]
        free = [to_box(c) for c in free_space]
        self.free_space = free
        pocket = (tool, heading, tuple(free_space))
        result: Prepared | Unworkable = Unworkable("clearance", "the lance does not fit here")
        if pocket not in self._no_fit:
            plans = planner.plan_passes(to_box(volume), heading, element_m)
            if lean_axis is not None:
                plans = [PassPlan(p.swept, tuple(replace(t, axis=lean_axis) for t in p.targets))
                         for p in plans]
            result = self._time_passes(tool, plans, boxes, free, heading)
        if isinstance(result, Unworkable) and tool == "secondary" and heading != "down":
            self._no_fit.add(pocket)  # the same pocket will not fit the lance next time either
            plunged = [
                p for piece in _slices(volume, heading, element_m[2])
                for p in planner.plan_passes(to_box(piece), "down", element_m)
            ]
            result = self._time_passes(tool, plunged, boxes, free, "down")
        if isinstance(result, Prepared):
            self.q = result.q_end
        return result

    def _time_passes(
        self, tool: str, plans: Sequence[PassPlan], boxes: list[Box], free: list[Box],
        heading: str,
    ) -> Prepared | Unworkable:
        passes: list[WorkPass] = []
        motions: list[TimedMotion] = []
        q = self.q
        min_clear = float("inf")
        total = 0.0
        rate = self.rates.get(tool)
        for plan in plans:
            result = plan_motion(
                self.arm, tool, q, plan.targets, boxes, [*free, plan.swept], self.site_box,
                blend=self.blend_waypoints,
            )
            if isinstance(result, MotionFailure):
                return Unworkable(result.reason, result.message)
            swept = to_cuboid(plan.swept)
            if tool == "scanner":  # the sensors read while the head sweeps its lane slowly
                duration = max(result.duration_s, max(swept.size[:2]) / self.sweep_speed_m_s)
            else:  # the arm places the tool, then the tool cuts at its rate
                duration = result.duration_s + (swept.volume / rate if rate else 0.0)
            passes.append(WorkPass(swept, duration))
            motions.append(self._record(tool, result))
            min_clear = min(min_clear, result.min_clearance_m)
            total += duration
            q = result.q_end
        return Prepared(tuple(passes), tuple(motions), total, min_clear, heading, q)

    def stow(self) -> TimedMotion | None:
        """Lift the tool straight out to above the ground, then go to the stowed configuration."""
        if np.allclose(self.q, self.arm.q_stow):
            return None
        tool = self.tool or "primary"
        p = self.arm.tool_position(self.q, tool)
        axis = self.arm.tool_axis(self.q, tool)
        lift = ToolTarget((float(p[0]), float(p[1]), max(float(p[2]), STOW_LIFT_Z_M)),
                          (float(axis[0]), float(axis[1]), float(axis[2])))
        free = [*self.free_space, to_box(Cuboid(
            (float(p[0]) - 0.5, float(p[1]) - 0.5, float(p[2]) - 0.2),
            (float(p[0]) + 0.5, float(p[1]) + 0.5, STOW_LIFT_Z_M + 1.0)))]
        lifted = plan_motion(self.arm, tool, self.q, [lift], [], free, self.site_box)
        waypoints = [self.q]
        if isinstance(lifted, MotionPlan):
            waypoints.append(lifted.q_end)  # else: already clear of the soil, go straight
        waypoints.append(np.array(self.arm.q_stow, dtype=float))
        traj = plan_segments(np.vstack(waypoints), limits_of(self.arm))
        self.q = np.array(self.arm.q_stow, dtype=float)
        n = max(2, int(traj.duration_s * MOTION_SAMPLES_PER_S) + 1)
        times = np.linspace(0.0, traj.duration_s, n)
        return TimedMotion(
            tool, traj.duration_s, tuple(round(float(t), 4) for t in times),
            tuple(tuple(round(float(v), 5) for v in traj.sample(t)) for t in times),
        )

    def _record(self, tool: str, plan: MotionPlan) -> TimedMotion:
        traj = plan.trajectory
        n = max(2, int(plan.duration_s * MOTION_SAMPLES_PER_S) + 1)
        times = np.linspace(0.0, plan.duration_s, n)
        return TimedMotion(
            tool, plan.duration_s, tuple(round(float(t), 4) for t in times),
            tuple(tuple(round(float(v), 5) for v in traj.sample(t)) for t in times),
        )



def _slices(volume: Cuboid, heading: str, depth_m: float) -> list[Cuboid]:
    """`volume` cut across `heading` into slices `depth_m` thick, in the order the face advances."""
    axis = {"+x": 0, "-x": 0, "+y": 1, "-y": 1}[heading]
    lo, hi = volume.lo[axis], volume.hi[axis]
    n = max(1, int(np.ceil((hi - lo) / depth_m - 1e-9)))
    edges = np.linspace(lo, hi, n + 1)
    cuts = [volume.with_face(axis, 0, float(edges[k])).with_face(axis, 1, float(edges[k + 1]))
            for k in range(n)]
    return cuts if heading.startswith("+") else cuts[::-1]
