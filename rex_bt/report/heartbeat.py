"""Progress off a terminal as on one: a line on stderr every few seconds while a run goes on."""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import TextIO

from rex_bt.record.event_kinds import StepEvent, TickEvent
from rex_bt.record.events import Event
from rex_bt.report.live import activity_of
from rex_bt.report.text import format_duration

HEARTBEAT_EVERY_S = 3.0  # wall seconds between progress lines


class Heartbeat:
    """A listener printing `label: sim 0:12:00, tick 150, Scan - top slice` every `every_s`."""

    def __init__(self, stream: TextIO, label: str, every_s: float = HEARTBEAT_EVERY_S,
                 clock: Callable[[], float] = time.monotonic, first: str | None = None) -> None:
        self.first = first  # said at the first tick: once the run got going, never before
        self.stream = stream
        self.label = label
        self.every_s = every_s
        self.clock = clock
        self.step: StepEvent | None = None
        self._last = clock()

    def __call__(self, event: Event) -> None:
        """Follow the steps; at a tick's end, a line if `every_s` passed since the last one."""
        match event.payload:
            case StepEvent() as step:
                self.step = step
            case TickEvent():
                if self.first is not None:
                    self.say(self.first)
                    self.first = None
                now = self.clock()
                if now - self._last >= self.every_s:
                    self._last = now
                    self.say(f"sim {format_duration(event.t_s)}, tick {event.tick}, "
                             f"{activity_of(self.step)}")

    def say(self, text: str) -> None:
        """One progress line, `label: text`, flushed at once."""
        print(f"{self.label}: {text}", file=self.stream, flush=True)
