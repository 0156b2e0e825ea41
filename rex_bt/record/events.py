"""The run's event stream: everything a listener (report, log, viewer, console) may know.

Listeners never drive the run. Every event carries the simulated time and the tick it happened
in, and one typed payload (`rex_bt.record.event_kinds`: one frozen dataclass per kind), whose
JSON is what the log writes, so a log is enough to rebuild the listing and the statistics.

Isolation: a listener that raises is detached at once, a `listener_failed` event and a line on
stderr name it, and the run goes on without it (a viewer's bug never halts the excavation).
"""

from __future__ import annotations

import sys
from collections.abc import Iterable, Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

from rex_bt.record.event_kinds import JSON, ListenerFailedEvent, Payload, payload_of

if TYPE_CHECKING:
    from rex_bt.interface import MonitoredGround
    from rex_bt.oracle import TruthOracle
    from rex_bt.world.scenario_types import Scenario
    from robot.model import RexArm

__all__ = ["JSON", "AttachingListener", "Event", "EventBus", "Listener", "listener_name"]


@dataclass(frozen=True)
class Event:
    """One thing that happened at simulated time `t_s` during tick `tick`."""

    t_s: float
    tick: int
    payload: Payload

    @property
    def kind(self) -> str:
        """The payload's kind (`step`, `command`, ...)."""
        return self.payload.KIND

    @property
    def data(self) -> dict[str, JSON]:
        """The payload as JSON (what the log writes as the event's `data`)."""
        return self.payload.to_json()

    @classmethod
    def of(cls, t_s: float, tick: int, kind: str, data: Mapping[str, JSON]) -> Event:
        """An event from its JSON parts (EventDataError when `data` does not fit `kind`)."""
        return cls(t_s, tick, payload_of(kind, data))


class Listener(Protocol):
    """Anything called with every event of a run; it must not change the run."""

    def __call__(self, event: Event) -> None:
        """Take one event."""


@runtime_checkable
class AttachingListener(Protocol):
    """A listener that also wants read-only views of the site, the ground and the arm (viewers).

    The runner calls `attach` once, before the first tick (on a resume, after the saved run's
    events so far were replayed to it).
    """

    def __call__(self, event: Event) -> None:
        """Take one event."""

    def attach(self, *, scenario: Scenario, ground: MonitoredGround, truth: TruthOracle | None,
               arm: RexArm) -> None:
        """Read what the view needs before the run starts.

        Args:
            scenario: the whole world (the view may draw what the supervisor does not know).
            ground: the run's ground, for its monitoring readings (the gas detector).
            truth: the ground's truth (true objects, soil), or None when it tells none.
            arm: the arm's model, for its links and its stowed configuration.
        """


def listener_name(listener: object) -> str:
    """A listener's name for a warning: its class, or the function's qualified name."""
    name = getattr(listener, "__qualname__", None)
    if isinstance(name, str):
        return name
    return type(listener).__qualname__


class EventBus:
    """Fan-out of events to listeners; keeps the events too unless `record` is off."""

    def __init__(self, record: bool = True) -> None:
        self._listeners: list[Listener] = []
        self.events: list[Event] = []
        self._record = record
        self.t_s = 0.0
        self.tick = 0

    @property
    def listeners(self) -> tuple[Listener, ...]:
        """The listeners still subscribed (a failed one is gone)."""
        return tuple(self._listeners)

    def subscribe(self, listener: Listener) -> None:
        """Call `listener` with every later event."""
        self._listeners.append(listener)

    def publish(self, payload: Payload) -> Event:
        """Publish one event at the current simulated time and tick."""
        event = Event(self.t_s, self.tick, payload)
        if self._record:
            self.events.append(event)
        self._deliver(event)
        return event

    def emit(self, kind: str, /, **data: JSON) -> Event:
        """Publish one event given by kind and JSON fields (checked against the kind's class)."""
        return self.publish(payload_of(kind, data))

    def attach(self, **views: Any) -> None:
        """Give each `AttachingListener` its read-only views (isolated like any delivery)."""
        for listener in self.listeners:
            if isinstance(listener, AttachingListener):
                try:
                    listener.attach(**views)
                except Exception as err:  # a viewer's bug never halts the run
                    self._isolate(listener, err)

    def replay(self, events: Iterable[Event]) -> None:
        """Take `events` as this bus's own so far and send each to the listeners (a resume)."""
        for event in events:
            if self._record:
                self.events.append(event)
            self._deliver(event)

    @contextmanager
    def detached(self) -> Iterator[None]:
        """No listeners inside the block (a state file keeps the events, not the listeners)."""
        listeners, self._listeners = self._listeners, []
        try:
            yield
        finally:
            self._listeners = listeners

    def _deliver(self, event: Event) -> None:
        failed: list[tuple[Listener, Exception]] = []
        for listener in list(self._listeners):
            try:
                listener(event)
            except Exception as err:  # isolated: detached, named, and the run goes on
                failed.append((listener, err))
        for broken, error in failed:  # after the others had this event: notices keep the order
            self._isolate(broken, error)

    def _isolate(self, listener: Listener, err: Exception) -> None:
        """Detach a listener that raised; say so on stderr and as a `listener_failed` event."""
        if listener in self._listeners:
            self._listeners.remove(listener)
        name = listener_name(listener)
        print(f"rex: warning: listener {name} raised {type(err).__name__}: {err}; "
              "detached, the run goes on without it", file=sys.stderr, flush=True)
        self.publish(ListenerFailedEvent(name, type(err).__name__, str(err)[:500]))
