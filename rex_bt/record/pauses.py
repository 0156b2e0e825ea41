"""The run's pauses: a guard that paused motion (a person in the danger zone) until it cleared."""

from __future__ import annotations

from collections.abc import Iterable

from rex_bt.record.event_kinds import GuardEvent
from rex_bt.record.events import Event
from rex_bt.record.results import Pause


def pauses_of(events: Iterable[Event]) -> tuple[Pause, ...]:
    """Each span a guard spent `paused`, in the order they began, from the run's events."""
    done: list[Pause] = []
    open_: dict[str, Pause] = {}
    for event in events:
        guard = event.payload
        if not isinstance(guard, GuardEvent):
            continue
        if guard.state == "paused" and guard.guard not in open_:
            open_[guard.guard] = Pause(guard.guard, guard.detail, event.t_s, None)
        elif guard.state != "paused" and guard.guard in open_:
            began = open_.pop(guard.guard)
            done.append(Pause(began.guard, began.detail, began.start_s, event.t_s))
    done.extend(open_.values())
    return tuple(sorted(done, key=lambda p: p.start_s))
