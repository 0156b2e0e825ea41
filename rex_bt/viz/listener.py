"""Events -> scene: the part of the viewer shared by the live view and the recording.

The world model is drawn only from `world_model` events (what the supervisor believes); the
truth from `ground.true_object_bounds()` is drawn once, as the ghost. The soil is re-read from
the ground's grid whenever the excavated volume has changed.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from rex_bt.interface import DESTRUCTIVE_TOOLS, MonitoredGround
from rex_bt.record.event_kinds import (
    GuardEvent,
    MotionEvent,
    OutcomeEvent,
    ReportEvent,
    StepEvent,
    ToolChangeEvent,
    TreeEvent,
    TruckMoveEvent,
    WorldModelEvent,
)
from rex_bt.record.events import Event
from rex_bt.viz.camera import camera_presets, set_camera
from rex_bt.viz.danger_view import DangerView
from rex_bt.viz.markers import Markers
from rex_bt.viz.robot_view import RobotView
from rex_bt.viz.scene import Scene, Sink
from rex_bt.world.geometry import Cuboid
from robot.model import TOOL_LINKS, RexArm

if TYPE_CHECKING:
    from rex_bt.oracle import TruthOracle
    from rex_bt.world.scenario_types import Scenario

_OBJECT_CHANGES = {"object_added", "object_updated", "object_extended", "target_identified"}


@dataclass(frozen=True)
class StepMark:
    """One line of the listing as the viewer saw it, with the tree at that moment."""

    n: int
    t_s: float
    activity: str
    region: str
    reason: str
    rule: str
    tree: str


class SceneListener:
    """Listens to a run and keeps its scene up to date; subclasses decide how time passes."""

    def __init__(self, sink: Sink) -> None:
        self.scene = Scene(sink)
        self.oracle: TruthOracle | None = None  # the soil and the true objects, when told
        self.site: Any = None  # the scenario's Site, for the statistics' field-goal line
        self.steps: list[StepMark] = []
        self.tree = ""
        self.outcome: dict[str, Any] | None = None
        self.tool: str | None = None
        self._excavated_m3 = -1.0
        self._activity = ""
        self.camera: dict[str, Any] = {}
        self.truth: dict[str, Cuboid] = {}
        self.markers = Markers(sink)
        self.danger: DangerView | None = None
        self.q_stow: Any = None  # the arm's stowed joints (set on attach)

    def attach(self, *, scenario: Scenario, ground: MonitoredGround, truth: TruthOracle | None,
               arm: RexArm) -> None:
        """Draw the site, the soil, the ghost and the robot before the run starts.

        Args:
            scenario: the whole world.
            ground: the run's ground (unused here: the view reads the truth).
            truth: the soil and the true objects (the ghost); None draws neither.
            arm: the arm's model.
        """
        self.oracle = truth
        self.site = scenario.site
        self.scene.target_name = scenario.target.name
        self.scene.draw_site(scenario.site.bounds)
        placement = getattr(arm, "placement", None)
        truck = None if placement is None else (placement.x_m, placement.y_m)
        self.camera = camera_presets(scenario.site.bounds, truck)
        zone = getattr(scenario, "danger_zone", None)
        if zone is not None:
            self.danger = DangerView(self.scene.sink, zone, scenario.site.bounds, truck)
        set_camera(self.scene.sink.vis, self.camera["presets"]["live"])
        self._refresh_soil(0.0)
        self.truth = dict(truth.true_object_bounds()) if truth is not None else {}
        self.scene.draw_truth(self.truth)
        self.tool = getattr(arm, "tool", None)
        self.q_stow = getattr(arm, "q_stow", np.zeros(arm.model.nq))
        self.scene.draw_robot(RobotView(arm), self.q_stow, self.tool)

    def __call__(self, event: Event) -> None:
        """Take one event: advance the clock, then draw what it changed."""
        self.advance_to(event.t_s)
        t_s = event.t_s
        match event.payload:
            case StepEvent() as step:
                self._activity = step.activity
                self.steps.append(StepMark(step.n, t_s, step.activity, step.region, step.reason,
                                           step.rule, self.tree))
            case TreeEvent(ascii=text):
                self.tree = text
            case WorldModelEvent() as change:
                self._believe(change, t_s)
            case ToolChangeEvent(to_tool=tool):
                self.tool = tool
                self.scene.mount(tool, t_s)
            case TruckMoveEvent(to_pose=(x_m, y_m, yaw_rad)) if self.scene.robot is not None:
                self.scene.robot.move_base(x_m, y_m, yaw_rad)  # the arm is stowed for a move
                self.scene.robot_pose(self.q_stow, t_s, hold=True)
            case MotionEvent() as motion:
                if motion.motion.tool != self.tool:
                    self.tool = motion.motion.tool
                    self.scene.mount(self.tool, motion.t0_s)
                if motion.motion.times_s and len(motion.motion.times_s) == len(motion.motion.q):
                    self._mark_motion(motion)
                    self.play(motion)
            case ReportEvent(kind="work", strikes=int(struck)) if struck > 0:
                self._strike(t_s)
            case OutcomeEvent() as outcome:
                self.outcome = outcome.to_json()
            case GuardEvent(guard="Danger zone clear", state=state) if self.danger is not None:
                self.danger.show(state != "ok", t_s)
                self.markers.labels.append((t_s, "danger/person", "person in the danger zone"
                                            if state != "ok" else "", self.danger.head_m))
        self._refresh_soil(t_s)

    # --- hooks ----------------------------------------------------------------------------
    def advance_to(self, t_s: float) -> None:
        """Simulated time has reached `t_s` (the live view sleeps here)."""

    def play(self, motion: MotionEvent) -> None:
        """Show the arm moving along `motion` (live: in real time; recorded: as keyframes)."""

    # --- events ---------------------------------------------------------------------------
    def _believe(self, change: WorldModelEvent, t_s: float) -> None:
        if change.change in _OBJECT_CHANGES and change.bounds is not None:
            self.scene.believe(change.name, change.role or "obstruction", change.bounds,
                               change.uncertainty_m or 0.0, t_s)
        elif change.change == "domain_active" and change.domain is not None:
            self.scene.operating(change.domain, t_s)
        elif change.change == "domain_completed":
            self.scene.operating(None, t_s)
            if self._activity != "scan" and change.domain is not None:
                self.scene.working(change.name, change.domain, t_s)

    def _strike(self, t_s: float) -> None:
        self.markers.strike(t_s)

    def _mark_motion(self, event: MotionEvent) -> None:
        robot, motion = self.scene.robot, event.motion
        links = TOOL_LINKS.get(motion.tool)
        if robot is not None and links is not None:
            tip = f"robot/{(links[1] or links[0])[-1]}"
            poses = [robot.poses(q) for q in motion.q]
            tips = np.array([pose[tip][:3, 3] for pose in poses if tip in pose])
            self.markers.motion(tips, event.end_s, motion.tool)
        if motion.tool in DESTRUCTIVE_TOOLS and event.swept is not None and self.truth:
            self.markers.primary_pass(event.swept, self.truth, event.t0_s)

    def _refresh_soil(self, t_s: float) -> None:
        if self.oracle is None:
            return
        soil = self.oracle.soil
        if soil.excavated_m3 != self._excavated_m3:
            self._excavated_m3 = soil.excavated_m3
            self.scene.soil(soil, t_s)
