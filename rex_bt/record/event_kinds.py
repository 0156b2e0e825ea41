"""The event kinds: one frozen dataclass per kind (its JSON form: `rex_bt.record.event_json`).

Each class's docstring says what the event means; `KINDS` maps a kind's name to its class.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, ClassVar, Literal, Self

from rex_bt.interface import Command, ScanCommand, TimedMotion
from rex_bt.record.event_json import (
    JSON,
    WHEN_SET,
    EventDataError,
    Payload,
    box,
    encode,
)
from rex_bt.world.geometry import Cuboid

Box = Cuboid  # a box in the site frame, written as `Cuboid.as_dict()` [m]


@dataclass(frozen=True)
class StepEvent(Payload):
    """One line of the explanation listing (`Step`), with the operating domain it planned."""

    KIND: ClassVar[str] = "step"
    n: int
    activity: str  # start | preplan | scan | primary | secondary | stop
    region: str
    reason: str
    rule: str
    domain: Box | None
    heading: str | None


@dataclass(frozen=True)
class TreeEvent(Payload):
    """The running leaf changed: its name and the whole tree with status marks."""

    KIND: ClassVar[str] = "tree"
    tip: str
    ascii: str


@dataclass(frozen=True)
class TreeShapeEvent(Payload):
    """The tree's nodes in pre-order ({i, p, name, cls, kind}), once before the first tick."""

    KIND: ClassVar[str] = "tree_shape"
    nodes: tuple[Mapping[str, JSON], ...]


@dataclass(frozen=True)
class TreeStatusEvent(Payload):
    """After a tick that changed it: one status letter per node, and the nodes' feedback."""

    KIND: ClassVar[str] = "tree_status"
    status: str  # R/S/F/I per node, pre-order
    # one message per node, pre-order as `status` ("" for an idle node or none); a list, not a
    # map keyed by index, so that each field of the log has one type and tabulates flat
    feedback: tuple[str, ...]

    @classmethod
    def of(cls, status: str, feedback: Mapping[str, str]) -> TreeStatusEvent:
        """The event of a snapshot: letters, and {node index: message} for the nodes not idle."""
        return cls(status, tuple(feedback.get(str(i), "") for i in range(len(status))))

    @property
    def feedback_by_index(self) -> dict[str, str]:
        """{node index: message} of the nodes with a message (what the viewers draw)."""
        return {str(i): text for i, text in enumerate(self.feedback) if text}


@dataclass(frozen=True)
class TickEvent(Payload):
    """The end of one tick: the root's status, the running leaf and the running counts."""

    KIND: ClassVar[str] = "tick"
    status: str
    tip: str
    clips: int
    passed: int
    extensions: int


@dataclass(frozen=True)
class BlackboardEvent(Payload):
    """A registered blackboard write (the enabled path, a failure) and who wrote it."""

    KIND: ClassVar[str] = "blackboard"
    key: str
    value: JSON
    writer: str
    rule: str | None = field(default=None, metadata=WHEN_SET)


@dataclass(frozen=True)
class TransitionEvent(Payload):
    """The evaluation enabled the next path, by this rule."""

    KIND: ClassVar[str] = "transition"
    path: str
    rule: str
    reason: str


@dataclass(frozen=True)
class WorldModelEvent(Payload):
    """A change of the supervisor's beliefs (`ModelChange`): an object, a domain, a disagreement.

    Object changes (object_added, object_updated, target_identified, object_extended) carry
    role, status, bounds, uncertainty_m; domain changes (domain_active, domain_completed) and
    worked_kept (a command a failed plan completed, free space from then on) carry domain (a
    box, as a step's `domain`; a step's `region` is the domain's name);
    map_disagreed carries the map's and the scan's boxes and their offset.
    """

    KIND: ClassVar[str] = "world_model"
    change: str
    name: str
    role: str | None = field(default=None, metadata=WHEN_SET)
    status: str | None = field(default=None, metadata=WHEN_SET)
    bounds: Box | None = field(default=None, metadata=WHEN_SET)
    uncertainty_m: float | None = field(default=None, metadata=WHEN_SET)
    domain: Box | None = field(default=None, metadata=WHEN_SET)
    map_bounds: Box | None = field(default=None, metadata=WHEN_SET)
    scan_bounds: Box | None = field(default=None, metadata=WHEN_SET)
    map_uncertainty_m: float | None = field(default=None, metadata=WHEN_SET)
    scan_uncertainty_m: float | None = field(default=None, metadata=WHEN_SET)
    scan_minus_map_m: tuple[float, ...] | None = field(default=None, metadata=WHEN_SET)
    source: str | None = field(default=None, metadata=WHEN_SET)
    seen: str | None = field(default=None, metadata=WHEN_SET)  # target_doubted: the close view

    @classmethod
    def of(cls, change: str, name: str, detail: Mapping[str, Any]) -> WorldModelEvent:
        """The event of one `ModelChange` (its detail as the JSON holds it)."""
        return cls.from_json({**encode(detail), "change": change, "name": name})


@dataclass(frozen=True)
class CommandEvent(Payload):
    """One message to the ground: a scan or a work command (`resent` after a halt)."""

    KIND: ClassVar[str] = "command"
    tool: str
    heading: str
    volume: Box
    passes: int
    duration_s: float
    resent: bool | None = field(default=None, metadata=WHEN_SET)

    @classmethod
    def of(cls, tool: str, command: Command, passes: int, duration_s: float, *,
           resent: bool = False) -> CommandEvent:
        """The event of sending `command` (a scan sweeps its domain heading down)."""
        if isinstance(command, ScanCommand):
            heading, volume = "down", command.domain
        else:
            heading, volume = command.heading, command.volume
        return cls(tool, heading, box(volume), passes, round(duration_s, 3),
                   True if resent else None)


@dataclass(frozen=True)
class ReportEvent(Payload):
    """One message back: a scan's detections, or a work pass's removed soil and contacts."""

    KIND: ClassVar[str] = "report"
    kind: Literal["scan", "work"]
    faults: tuple[str, ...]
    detections: int | None = field(default=None, metadata=WHEN_SET)  # scan
    removed_m3: float | None = field(default=None, metadata=WHEN_SET)  # work
    contacts: int | None = field(default=None, metadata=WHEN_SET)  # work: every touch
    strikes: int | None = field(default=None, metadata=WHEN_SET)  # work: the destructive ones
    halted: bool | None = field(default=None, metadata=WHEN_SET)  # work: the pass was broken off


@dataclass(frozen=True)
class StrikeEvent(Payload):
    """A strike ended the dig: the command, the contact, what was believed there, what was hit.

    `true_object` is the truth's name, set by the runner (as the result's `strike.true_object`).
    """

    KIND: ClassVar[str] = "strike"
    command: str
    contact: Box
    believed: str  # the known object whose envelope held the contact, or "nothing known"
    true_object: str | None  # the ground's name of the object struck (None: not known)


@dataclass(frozen=True)
class MotionEvent(Payload):
    """A timed arm motion starting at `t0_s` [s]; a work pass's `swept` box when it is one."""

    KIND: ClassVar[str] = "motion"
    motion: TimedMotion
    t0_s: float
    swept: Box | None = field(default=None, metadata=WHEN_SET)

    @property
    def end_s(self) -> float:
        """When the motion ends [s]."""
        return self.t0_s + self.motion.duration_s

    def to_json(self) -> dict[str, JSON]:
        """The motion's fields beside t0_s (the log's flat `motion` data)."""
        m = self.motion
        out: dict[str, JSON] = {"tool": m.tool, "t0_s": self.t0_s, "duration_s": m.duration_s,
                                "times_s": list(m.times_s), "q": [list(q) for q in m.q]}
        if self.swept is not None:
            out["swept"] = self.swept.as_dict()
        return out

    @classmethod
    def from_json(cls, data: Mapping[str, JSON]) -> Self:
        """Read the flat `motion` data back into a TimedMotion."""
        if not isinstance(data, Mapping):
            raise EventDataError(f"motion: expected an object, found {data!r}"[:120])
        flat = _MotionJSON.from_json(data)
        motion = TimedMotion(flat.tool, flat.duration_s, flat.times_s, flat.q)
        return cls(motion, flat.t0_s, flat.swept)


@dataclass(frozen=True)
class _MotionJSON(Payload):
    """The wire form of `MotionEvent` (checked like any payload)."""

    KIND: ClassVar[str] = "motion"
    tool: str
    t0_s: float
    duration_s: float
    times_s: tuple[float, ...]
    q: tuple[tuple[float, ...], ...]
    swept: Box | None = field(default=None, metadata=WHEN_SET)


@dataclass(frozen=True)
class ToolChangeEvent(Payload):
    """A tool change at the rack (`from_tool` null: mounting the first tool)."""

    KIND: ClassVar[str] = "tool_change"
    from_tool: str | None
    to_tool: str
    duration_s: float


@dataclass(frozen=True)
class TruckMoveEvent(Payload):
    """The truck re-parked (issue 24): its base from (x, y, yaw) to (x, y, yaw) [m, m, rad]."""

    KIND: ClassVar[str] = "truck_move"
    from_pose: tuple[float, float, float]
    to_pose: tuple[float, float, float]
    duration_s: float  # stowing plus the move [s]
    reason: str


@dataclass(frozen=True)
class GuardEvent(Payload):
    """A safety guard changed state (ok, paused, halted, degraded, refused)."""

    KIND: ClassVar[str] = "guard"
    guard: str
    state: str
    detail: str


@dataclass(frozen=True)
class HaltEvent(Payload):
    """A halt: of the run (no `arm_q`), or of the command under way, the arm at `arm_q`.

    `arm_q` is one joint configuration [rad, m] (a motion's `q` is a list of them).
    """

    KIND: ClassVar[str] = "halt"
    reason: str
    arm_q: tuple[float, ...] | None = field(default=None, metadata=WHEN_SET)

    @property
    def of_run(self) -> bool:
        """The run halted (not only the command a leaf broke off)."""
        return self.arm_q is None


@dataclass(frozen=True)
class SafeStateEvent(Payload):
    """After a halt: the tool is off; the arm stowed unless someone is in the danger zone."""

    KIND: ClassVar[str] = "safe_state"
    tool_off: bool
    stowed: bool


@dataclass(frozen=True)
class ResumeEvent(Payload):
    """The run goes on after a halt (the operator's Resume, or `--resume` at saved `ticks`)."""

    KIND: ClassVar[str] = "resume"
    reason: str
    ticks: int | None = field(default=None, metadata=WHEN_SET)


@dataclass(frozen=True)
class OutcomeEvent(Payload):
    """How the run ended: exposed | not_found | unreachable | halted, and why."""

    KIND: ClassVar[str] = "outcome"
    outcome: str | None
    reason: str


@dataclass(frozen=True)
class ExceptionEvent(Payload):
    """A bug (not a REX error) in a leaf halted the run: its type, message and traceback."""

    KIND: ClassVar[str] = "exception"
    error: str
    message: str
    traceback: str


@dataclass(frozen=True)
class ListenerFailedEvent(Payload):
    """A listener raised: it was detached and the run went on without it."""

    KIND: ClassVar[str] = "listener_failed"
    listener: str
    error: str
    message: str


KINDS: dict[str, type[Payload]] = {cls.KIND: cls for cls in (
    StepEvent, TreeEvent, TreeShapeEvent, TreeStatusEvent, TickEvent, BlackboardEvent,
    TransitionEvent, WorldModelEvent, CommandEvent, ReportEvent, StrikeEvent, MotionEvent,
    ToolChangeEvent, TruckMoveEvent,
    GuardEvent, HaltEvent, SafeStateEvent, ResumeEvent, OutcomeEvent, ExceptionEvent,
    ListenerFailedEvent)}


def payload_of(kind: str, data: Mapping[str, JSON]) -> Payload:
    """The payload of an event of `kind` from its JSON data (EventDataError if it does not fit)."""
    cls = KINDS.get(kind)
    if cls is None:
        raise EventDataError(f"unknown event kind {kind!r}"[:120])
    return cls.from_json(data)
