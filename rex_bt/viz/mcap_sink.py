"""`rex run --mcap FILE`: a listener writing the run as MCAP, which Foxglove opens with no plug-in.

Topics and schemas: `rex_bt.viz.mcap_topics`. Every message's log time is the simulated time of
what it shows [ns from the run's start]. The file also carries the run's JSON-lines log, line by
line (`/rex/record`), so `rex report FILE.mcap` rebuilds the listing from it alone.

Like the viewer, it reads the ground (the soil grid, the true objects, the gas detector) and the
arm model only through the read-only views `attach` hands it; on a resume the saved events come
first and the scene is drawn at `attach`.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import IO, TYPE_CHECKING, Any

import foxglove
import numpy as np
from foxglove import Context
from foxglove.mcap import MCAPWriteOptions
from foxglove.messages import SceneUpdate

from rex_bt.errors import RexError
from rex_bt.interface import DESTRUCTIVE_TOOLS, MonitoredGround
from rex_bt.record.event_kinds import (
    HaltEvent,
    MotionEvent,
    ReportEvent,
    StepEvent,
    TickEvent,
    ToolChangeEvent,
    TreeShapeEvent,
    TreeStatusEvent,
    WorldModelEvent,
)
from rex_bt.record.events import Event
from rex_bt.record.log import dump_line, result_line, tick_line
from rex_bt.record.results import RunResult
from rex_bt.viz.mcap_arm import ArmFrames
from rex_bt.viz.mcap_log import log_of
from rex_bt.viz.mcap_scene import ns_of, update
from rex_bt.viz.mcap_topics import RECORD_TOPIC, Topics
from rex_bt.viz.mcap_world import WorldScene
from rex_bt.world.geometry import Cuboid

if TYPE_CHECKING:
    from rex_bt.oracle import TruthOracle
    from rex_bt.world.scenario_types import Scenario
    from robot.model import RexArm

CHUNK_BYTES = 64 * 1024  # a killed run loses at most this much (uncompressed) of the end
TOOLS = ("scanner", "primary", "secondary")  # tool_index on /rex/plot/tool (-1: none)
_OBJECT_CHANGES = {"object_added", "object_updated", "object_extended", "target_identified"}


class McapError(RexError):
    """The MCAP file cannot be written."""


class McapSink:
    """An `AttachingListener` writing one run to `target` (a path or a seekable binary file)."""

    def __init__(self, target: str | os.PathLike[str] | IO[bytes],
                 header: dict[str, Any]) -> None:
        self.context = Context()
        where = str(target) if isinstance(target, str | os.PathLike) else target
        try:
            options = MCAPWriteOptions(chunk_size=CHUNK_BYTES)
            self._writer: Any = foxglove.open_mcap(where, allow_overwrite=True,
                                                   context=self.context, writer_options=options)
        except Exception as err:  # the SDK's own error types: one line naming the file
            raise McapError(f"{target}: cannot write the MCAP: {err}") from None
        self.topics = Topics.open(self.context)
        self.scene = WorldScene(self._publish_scene)
        self.arm: ArmFrames | None = None
        self.ground: MonitoredGround | None = None
        self.truth: TruthOracle | None = None
        self.tool: str | None = None
        self._q: Any = None
        self._t_s = 0.0
        self._tick_events: list[Event] = []
        self._pending: Event | None = None  # the tick event, written once its tick is over
        self._status: TreeStatusEvent | None = None
        self._names: list[str] = []
        self._activity = ""
        self._target: str | None = None
        self._removed_m3 = 0.0
        self._excavated_m3 = -1.0
        self._gas_at: float | None = None
        self._swept: Cuboid | None = None
        self._unplayed: list[Event] = []  # motions before `attach` (a resume's saved ones)
        self._record(header, 0.0)

    # --- the listener ------------------------------------------------------------------------
    def attach(self, *, scenario: Scenario, ground: MonitoredGround, truth: TruthOracle | None,
               arm: RexArm) -> None:
        """Draw the site, the truth (when the ground tells it), the soil and the arm as they are."""
        t = self._t_s
        self.ground, self.truth = ground, truth
        self._target = scenario.target.name
        self.scene.draw_site(scenario.site.bounds, t)
        self.scene.draw_truth(dict(truth.true_object_bounds()) if truth is not None else {}, t)
        self.arm = ArmFrames(arm)
        resumed = self._q is not None or bool(self._unplayed)
        self._pose(arm.q_stow, 0.0)
        for event in self._unplayed:  # the saved run's motions, at their own times
            self._draw(event)
        self._unplayed = []
        if resumed:
            self._pose(self._q, t)  # where the saved run left the arm
        self._mount(self.tool, t)
        self._refresh_soil(t)

    def __call__(self, event: Event) -> None:
        """Take one event: the log line, then what it changes on each topic."""
        t = self._t_s = event.t_s
        self._keep(event)
        match event.payload:
            case StepEvent() as step:
                self._activity = step.activity
                self.topics.steps.log(log_of(event), log_time=ns_of(t))
            case TickEvent():
                self._pending = event
                self._sample_gas(t)
            case TreeStatusEvent() as status:
                self._status = status
            case TreeShapeEvent(nodes=nodes):
                self._names = [str(n.get("name", "")) for n in nodes]
                self.topics.write_json("/rex/tree_shape", {"nodes": [dict(n) for n in nodes]},
                                       ns_of(t))
            case _:
                self.topics.events.log(log_of(event), log_time=ns_of(t))
                self._draw(event)
        self._refresh_soil(t)

    def close(self, result: RunResult | None = None) -> None:
        """Write the last tick and, when the run finished, its result; finish the file."""
        if self._writer is None:
            return
        self._flush_tick()
        if result is not None:
            self._record(result_line(result), self._t_s)
        self._writer.close()
        self._writer = None

    # --- what each event changes -------------------------------------------------------------
    def _draw(self, event: Event) -> None:
        t = event.t_s
        if self.arm is None and isinstance(event.payload, MotionEvent | HaltEvent):
            self._unplayed.append(event)  # drawn once `attach` gives the arm
            return
        match event.payload:
            case WorldModelEvent() as change:
                self._believe(change, t)
            case ToolChangeEvent(to_tool=tool):
                self._mount(tool, t)
            case MotionEvent() as motion:
                self._play(motion)
            case ReportEvent(kind="work", removed_m3=removed, strikes=struck):
                self._removed_m3 += removed or 0.0
                self.topics.write_json("/rex/plot/removed", {
                    "removed_m3": round(self._removed_m3, 9), "pass_m3": removed or 0.0}, ns_of(t))
                if struck and self._swept is not None:
                    self.scene.strike(self._swept, t)
            case HaltEvent(arm_q=q) if q is not None:
                self._pose(q, t)

    def _believe(self, change: WorldModelEvent, t: float) -> None:
        if change.change in _OBJECT_CHANGES and change.bounds is not None:
            target = change.role == "target" or change.name == self._target
            self.scene.believe(change.name, target, change.bounds, change.uncertainty_m or 0.0, t)
        elif change.change == "domain_active" and change.domain is not None:
            self.scene.operating(change.domain, t)
        elif change.change == "domain_completed":
            self.scene.operating(None, t)
            if self._activity != "scan" and change.domain is not None:
                self.scene.working(change.name, change.domain, t)

    def _play(self, event: MotionEvent) -> None:
        motion, t0 = event.motion, event.t0_s
        if motion.tool != self.tool:
            self._mount(motion.tool, t0)
        self._tool_sample(motion.tool, 1, t0)
        tips: list[list[float]] = []
        for dt, q in zip(motion.times_s, motion.q, strict=False):
            tip = self._pose(q, t0 + dt)
            if tip is not None:
                tips.append(tip)
        self.scene.trail(motion.tool, tips, event.end_s)
        self._tool_sample(motion.tool, 0, event.end_s)
        if motion.tool in DESTRUCTIVE_TOOLS and event.swept is not None:
            self._swept = event.swept
            near = self.scene.primary_pass(event.swept, t0)
            if near is not None:
                self.topics.write_json("/rex/plot/clearance", {
                    "clearance_m": round(near[0], 6), "closest_m": round(self.scene.closest_m, 6),
                    "object": near[1]}, ns_of(t0))

    def _pose(self, q: Any, t: float) -> list[float] | None:
        """The arm at `q` from `t` on: frames and joint states; the tool tip [m]."""
        self._q = q
        if self.arm is None:
            return None
        poses = self.arm.poses(np.asarray(q, dtype=float))
        self.topics.tf.log(self.arm.transforms(t), log_time=ns_of(t))
        self.topics.joints.log(self.arm.joint_states(q, t), log_time=ns_of(t))
        return self.arm.tip(poses, self.tool) if self.tool is not None else None

    def _mount(self, tool: str | None, t: float) -> None:
        self.tool = tool
        if self.arm is not None:
            shown, hidden = self.arm.link_entities(tool, t)
            self._publish_scene("robot", update(shown, hidden, t), t)
        self._tool_sample(tool, 0, t)

    # --- time series, the tree, the record ---------------------------------------------------
    def _tool_sample(self, tool: str | None, working: int, t: float) -> None:
        index = TOOLS.index(tool) if tool in TOOLS else -1
        self.topics.write_json("/rex/plot/tool", {"tool": tool or "none", "tool_index": index,
                                                  "working": working}, ns_of(t))

    def _sample_gas(self, t: float) -> None:
        if self.ground is None or t == self._gas_at:
            return
        self._gas_at = t
        self.topics.write_json("/rex/plot/gas", {"gas_ppm": round(float(self.ground.gas_ppm(t)),
                                                                   6)}, ns_of(t))

    def _refresh_soil(self, t: float) -> None:
        if self.truth is None:
            return
        soil = self.truth.soil
        if soil.excavated_m3 != self._excavated_m3:
            self._excavated_m3 = soil.excavated_m3
            self.scene.soil(soil, t)

    def _keep(self, event: Event) -> None:
        """Buffer the event for its tick's log line; a new tick writes the last one."""
        if self._tick_events and event.tick != self._tick_events[0].tick:
            self._flush_tick()
        self._tick_events.append(event)

    def _flush_tick(self) -> None:
        if self._tick_events:
            first = self._tick_events[0]
            self._record(tick_line(self._tick_events), first.t_s)
            self._tick_events = []
        if self._pending is not None:
            self._write_tree(self._pending)
            self._pending = None

    def _write_tree(self, event: Event) -> None:
        assert isinstance(event.payload, TickEvent)
        tick = event.payload
        letters = self._status.status if self._status is not None else ""
        feedback = self._status.feedback_by_index if self._status is not None else {}
        running = [name for name, s in zip(self._names, letters, strict=False) if s == "R"]
        self.topics.write_json("/rex/tree", {
            "tick": event.tick, "t_s": round(event.t_s, 6), "status": tick.status,
            "tip": tick.tip, "clips": tick.clips, "passed": tick.passed,
            "extensions": tick.extensions, "nodes": letters, "running": running,
            "feedback": feedback}, ns_of(event.t_s))

    def _record(self, doc: dict[str, Any], t: float) -> None:
        data = dump_line(doc).encode("utf-8")
        self.topics.json[RECORD_TOPIC].log(data, log_time=ns_of(t))

    def _publish_scene(self, namespace: str, scene: SceneUpdate, t: float) -> None:
        self.topics.scenes[namespace].log(scene, log_time=ns_of(t))


def open_mcap_sink(path: str | Path, header: dict[str, Any]) -> McapSink:
    """The sink for `rex run --mcap PATH` (McapError, one line, when it cannot be written)."""
    return McapSink(Path(path), header)
