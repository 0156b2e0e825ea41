"""Events -> scene: the part of the viewer shared by the live view and the recording.

The world model is drawn only from `world_model` events (what the supervisor believes); the
truth from `ground.true_object_bounds()` is drawn once, as the ghost. The soil is re-read from
the ground's grid whenever the excavated volume has changed.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from rex_bt.interface import DESTRUCTIVE_TOOLS
from rex_bt.run.events import Event
from rex_bt.viz.camera import camera_presets, set_camera
from rex_bt.viz.markers import Markers
from rex_bt.viz.robot_view import RobotView
from rex_bt.viz.scene import Scene, Sink, cuboid_of
from rex_bt.world.geometry import Cuboid
from robot.model import TOOL_LINKS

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


@dataclass(frozen=True)
class MotionSamples:
    """A planned trajectory: joint vectors `q` at times `t0_s + times_s` [s]."""

    tool: str
    t0_s: float
    duration_s: float
    times_s: tuple[float, ...]
    q: tuple[tuple[float, ...], ...]


class SceneListener:
    """Listens to a run and keeps its scene up to date; subclasses decide how time passes."""

    def __init__(self, sink: Sink) -> None:
        self.scene = Scene(sink)
        self.ground: Any = None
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

    def attach(self, *, scenario: Any, ground: Any, arm: Any) -> None:
        """Draw the site, the soil, the ghost and the robot before the run starts."""
        self.ground = ground
        self.site = scenario.site
        self.scene.target_name = scenario.target.name
        self.scene.draw_site(scenario.site.bounds)
        placement = getattr(arm, "placement", None)
        truck = None if placement is None else (placement.x_m, placement.y_m)
        self.camera = camera_presets(scenario.site.bounds, truck)
        set_camera(self.scene.sink.vis, self.camera["presets"]["overview"])
        self._refresh_soil(0.0)
        self.truth = dict(ground.true_object_bounds())
        self.scene.draw_truth(self.truth)
        self.tool = getattr(arm, "tool", None)
        self.scene.draw_robot(RobotView(arm), getattr(arm, "q_stow", np.zeros(arm.model.nq)),
                              self.tool)

    def __call__(self, event: Event) -> None:
        """Take one event: advance the clock, then draw what it changed."""
        self.advance_to(event.t_s)
        handler = getattr(self, f"_on_{event.kind}", None)
        if handler is not None:
            handler(event)
        self._refresh_soil(event.t_s)

    # --- hooks ----------------------------------------------------------------------------
    def advance_to(self, t_s: float) -> None:
        """Simulated time has reached `t_s` (the live view sleeps here)."""

    def play(self, motion: MotionSamples) -> None:
        """Show the arm moving along `motion` (live: in real time; recorded: as keyframes)."""

    # --- events ---------------------------------------------------------------------------
    def _on_step(self, event: Event) -> None:
        d = event.data
        self._activity = str(d.get("activity", ""))
        self.steps.append(StepMark(int(d.get("n", len(self.steps) + 1)), event.t_s,
                                   self._activity, str(d.get("region", "")),
                                   str(d.get("reason", "")), str(d.get("rule", "")), self.tree))

    def _on_tree(self, event: Event) -> None:
        self.tree = str(event.data.get("ascii", ""))

    def _on_world_model(self, event: Event) -> None:
        d = event.data
        change = d.get("change")
        if change in _OBJECT_CHANGES and isinstance(d.get("bounds"), dict):
            self.scene.believe(str(d["name"]), str(d.get("role", "obstruction")),
                               cuboid_of(d["bounds"]), float(d.get("uncertainty_m") or 0.0),
                               event.t_s)
        elif change == "domain_active" and isinstance(d.get("region"), dict):
            self.scene.operating(cuboid_of(d["region"]), event.t_s)
        elif change == "domain_completed":
            self.scene.operating(None, event.t_s)
            if self._activity != "scan" and isinstance(d.get("region"), dict):
                self.scene.working(str(d.get("name", "domain")), cuboid_of(d["region"]),
                                   event.t_s)

    def _on_tool_change(self, event: Event) -> None:
        self.tool = str(event.data.get("to_tool"))
        self.scene.mount(self.tool, event.t_s)

    def _on_motion(self, event: Event) -> None:
        d = event.data
        tool = str(d.get("tool", self.tool))
        if tool != self.tool:
            self.tool = tool
            self.scene.mount(tool, float(d.get("t0_s", event.t_s)))
        times = tuple(float(t) for t in d.get("times_s", ()))
        qs = tuple(tuple(float(v) for v in q) for q in d.get("q", ()))
        if times and len(times) == len(qs):
            motion = MotionSamples(tool, float(d.get("t0_s", event.t_s)),
                                   float(d.get("duration_s", times[-1])), times, qs)
            self._mark_motion(motion, d.get("swept"))
            self.play(motion)

    def _on_report(self, event: Event) -> None:
        if event.data.get("kind") == "work" and int(event.data.get("strikes") or 0) > 0:
            self.markers.strike(event.t_s)

    def _mark_motion(self, motion: MotionSamples, swept: object) -> None:
        robot = self.scene.robot
        links = TOOL_LINKS.get(motion.tool)
        if robot is not None and links is not None:
            tip = f"robot/{(links[1] or links[0])[-1]}"
            poses = [robot.poses(q) for q in motion.q]
            tips = np.array([pose[tip][:3, 3] for pose in poses if tip in pose])
            self.markers.motion(tips, motion.t0_s + motion.duration_s)
        if motion.tool in DESTRUCTIVE_TOOLS and isinstance(swept, dict) and self.truth:
            self.markers.primary_pass(cuboid_of(swept), self.truth, motion.t0_s)

    def _on_outcome(self, event: Event) -> None:
        self.outcome = dict(event.data)

    def _refresh_soil(self, t_s: float) -> None:
        if self.ground is None:
            return
        soil = self.ground.soil
        if soil.excavated_m3 != self._excavated_m3:
            self._excavated_m3 = soil.excavated_m3
            self.scene.soil(soil, t_s)
