"""The run's event stream: everything a listener (report, log, viewer, console) may know.

Listeners never drive the run. Every event carries the simulated time and the tick it happened in.
Payloads are plain JSON-able data (floats rounded where they are written), so a JSON-lines log of
the events is enough to rebuild the listing and the statistics without re-running.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

JSON = Any

# Event kinds and their payloads (keys of `data`):
#   "step":        n, activity (start|preplan|scan|primary|secondary|stop), region, reason, rule,
#                  tool, heading, domain (Cuboid.as_dict() or None)
#   "tree":        tip (name of the running leaf), ascii (the tree with status marks)
#   "tree_shape":  nodes (pre-order list of {i, p, name, cls, kind}), once before the first tick
#   "tree_status": status (one letter R/S/F/I per node, pre-order), feedback ({index: text}
#                  for the nodes not idle), after every tick that changed either
#   "blackboard":  key, value
#   "world_model": change (object_added|object_updated|target_identified|domain_active|
#                  domain_completed|object_extended), name, role, status, bounds, uncertainty_m
#   "command":     tool, heading, volume (dict), passes (int)       -- one message to the ground
#   "report":      kind (scan|work), detections, removed_m3, contacts, halted  -- one message back
#   "motion":      tool, t0_s, duration_s, times_s (list), q (list of joint vectors)
#   "soil":        tool, swept (dict), removed_m3                   -- one completed pass
#   "tool_change": from_tool, to_tool, duration_s
#   "guard":       guard, state, detail
#   "halt":        reason
#   "outcome":     outcome (exposed|not_found|unreachable|halted), reason


@dataclass(frozen=True)
class Event:
    """One thing that happened at simulated time `t_s` during tick `tick`."""

    t_s: float
    tick: int
    kind: str
    data: dict[str, JSON] = field(default_factory=dict)

    def as_json(self) -> dict[str, JSON]:
        """A JSON-able dict, as one line of the log."""
        return {"t_s": round(self.t_s, 3), "tick": self.tick, "kind": self.kind, **self.data}


Listener = Callable[[Event], None]


class EventBus:
    """Fan-out of events to listeners; keeps nothing itself unless `record` is set."""

    def __init__(self, record: bool = True) -> None:
        self._listeners: list[Listener] = []
        self.events: list[Event] = []
        self._record = record
        self.t_s = 0.0
        self.tick = 0

    def subscribe(self, listener: Listener) -> None:
        """Call `listener` with every later event."""
        self._listeners.append(listener)

    def emit(self, kind: str, /, **data: JSON) -> Event:
        """Publish one event at the current simulated time and tick."""
        event = Event(self.t_s, self.tick, kind, data)
        if self._record:
            self.events.append(event)
        for listener in self._listeners:
            listener(event)
        return event
