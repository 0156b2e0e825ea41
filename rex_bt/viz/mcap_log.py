"""Events as Foxglove `Log` messages: a level by what the event means, a line a person reads.

`name` is `rex.<kind>`, so the Log panel can filter by kind; the message is the step's listing
line, the tree's drawing, a motion's summary, or else the event's data as compact JSON (the
same fields the JSON-lines log holds).
"""

from __future__ import annotations

import json

from foxglove.messages import Log, LogLevel

from rex_bt.record.event_kinds import (
    ExceptionEvent,
    GuardEvent,
    HaltEvent,
    ListenerFailedEvent,
    MotionEvent,
    OutcomeEvent,
    ReportEvent,
    ResumeEvent,
    SafeStateEvent,
    StepEvent,
    TransitionEvent,
    TreeEvent,
)
from rex_bt.record.events import Event
from rex_bt.record.log import event_data
from rex_bt.viz.mcap_scene import stamp

_INFO_KINDS = {"transition", "tool_change", "world_model", "resume", "step"}
_GUARD_LEVELS = {"ok": LogLevel.Info, "halted": LogLevel.Error}


def step_text(step: StepEvent) -> str:
    """The listing's line of a step: number, activity, region, reason and rule."""
    return f"{step.n}. {step.activity} {step.region}: {step.reason} (rule {step.rule})"


def level_of(event: Event) -> LogLevel:
    """How much the event matters to someone reading the log."""
    match event.payload:
        case ExceptionEvent():
            return LogLevel.Fatal
        case HaltEvent() | OutcomeEvent(outcome="halted"):
            return LogLevel.Error
        case ReportEvent(strikes=int(n)) if n > 0:
            return LogLevel.Error
        case ReportEvent(faults=faults) if faults:
            return LogLevel.Warning
        case GuardEvent(state=state):
            return _GUARD_LEVELS.get(state, LogLevel.Warning)
        case SafeStateEvent() | ListenerFailedEvent():
            return LogLevel.Warning
        case OutcomeEvent(outcome=outcome):
            return LogLevel.Info if outcome == "exposed" else LogLevel.Warning
        case ResumeEvent() | TransitionEvent():
            return LogLevel.Info
    return LogLevel.Info if event.kind in _INFO_KINDS else LogLevel.Debug


def text_of(event: Event) -> str:
    """The message of an event's Log line."""
    match event.payload:
        case StepEvent() as step:
            return step_text(step)
        case TreeEvent(ascii=drawing):
            return drawing
        case MotionEvent(motion=motion, t0_s=t0):
            return (f"{motion.tool} moves for {motion.duration_s:.2f} s from t = {t0:.2f} s "
                    f"({len(motion.q)} samples; joints on /rex/joint_states)")
    return json.dumps(event_data(event), sort_keys=True, separators=(",", ":"))


def log_of(event: Event) -> Log:
    """The event as one Foxglove Log message, stamped with its simulated time."""
    return Log(timestamp=stamp(event.t_s), level=level_of(event), message=text_of(event),
               name=f"rex.{event.kind}", file="", line=0)
