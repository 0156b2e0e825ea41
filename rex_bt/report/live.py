"""Output as it happens: the listing's steps as the supervisor decides them, and a status line.

`LiveListing` is a listener: each `step` event prints that step in the listing's own format
(`listing.step_lines`), each pause when it ends, so that what a terminal shows by the end is the
listing. `StatusLine` redraws one line in place on a terminal: the simulated clock, the tick,
the step under way and the running leaf. Neither changes the run; neither writes off a terminal
unless told to.
"""

from __future__ import annotations

import shutil
import time
from typing import TextIO

from rex_bt.record.event_kinds import GuardEvent, StepEvent, TickEvent
from rex_bt.record.events import Event
from rex_bt.record.results import Pause, Step
from rex_bt.report.listing import ACTIVITY_TITLES, pause_line, step_lines
from rex_bt.report.text import format_duration

STREAM_NUMBER_WIDTH = 2  # the final count is not known yet: room for 99 steps, as most runs
STATUS_EVERY_S = 0.1  # redraw the status line at most ten times a second (wall clock)


def activity_of(step: StepEvent | None) -> str:
    """`Primary Excavation - top slice`: the step under way, as the listing titles it."""
    if step is None:
        return "starting"
    title = ACTIVITY_TITLES.get(step.activity, step.activity.capitalize())
    return f"{title} - {step.region}" if step.region else title


class StatusLine:
    """One line on a terminal, redrawn in place: `sim 0:03:50  tick 64  Scan - top slice ...`."""

    def __init__(self, stream: TextIO, label: str = "rex run") -> None:
        self.stream = stream
        self.label = label
        self.step: StepEvent | None = None
        self._last_draw = -1.0
        self._drawn = False

    def __call__(self, event: Event) -> None:
        """Follow the steps; redraw at the end of a tick (throttled)."""
        match event.payload:
            case StepEvent() as step:
                self.step = step
            case TickEvent(tip=tip):
                now = time.monotonic()
                if now - self._last_draw >= STATUS_EVERY_S:
                    self._last_draw = now
                    self.draw(self.text(event.t_s, event.tick, tip))

    def text(self, t_s: float, tick: int, tip: str) -> str:
        """The status as it stands: clock, tick, activity, running leaf."""
        leaf = f"  ({tip})" if tip else ""
        return (f"{self.label}: sim {format_duration(t_s)}  tick {tick}  "
                f"{activity_of(self.step)}{leaf}")

    def draw(self, text: str) -> None:
        """Replace the line with `text`, cut to the terminal's width."""
        width = shutil.get_terminal_size((100, 24)).columns - 1
        self.stream.write("\r" + text[:width] + "\x1b[K")
        self.stream.flush()
        self._drawn = True

    def clear(self) -> None:
        """Wipe the line (before other output, and at the end)."""
        if self._drawn:
            self.stream.write("\r\x1b[K")
            self.stream.flush()
            self._drawn = False


class LiveListing:
    """Print the listing's head now, then each step as it is decided and each pause as it ends."""

    def __init__(self, out: TextIO, head: str, status: StatusLine | None = None) -> None:
        self.out = out
        self.status = status
        self.steps = 0
        self._paused: dict[str, Pause] = {}
        self._write(f"{head}\n\n")

    def __call__(self, event: Event) -> None:
        """Print what the event adds to the listing; then let the status line follow."""
        match event.payload:
            case StepEvent() as s:
                self.steps += 1
                step = Step(s.n, s.activity, s.region, s.reason, s.rule, round(event.t_s, 1))
                self._write("\n".join(step_lines(step, STREAM_NUMBER_WIDTH)) + "\n")
            case GuardEvent(guard=guard, state="paused", detail=detail):
                self._paused.setdefault(guard, Pause(guard, detail, event.t_s, None))
            case GuardEvent(guard=guard) if guard in self._paused:
                began = self._paused.pop(guard)
                self._write(pause_line(Pause(guard, began.detail, round(began.start_s, 1),
                                             round(event.t_s, 1)), STREAM_NUMBER_WIDTH) + "\n")
        if self.status is not None:
            self.status(event)

    def finish(self) -> None:
        """The run ended: pauses still on, `(no steps)` if there were none; wipe the status."""
        for pause in self._paused.values():
            self._write(pause_line(pause, STREAM_NUMBER_WIDTH) + "\n")
        self._paused.clear()
        if not self.steps:
            self._write("(no steps)\n")
        if self.status is not None:
            self.status.clear()

    def _write(self, text: str) -> None:
        if self.status is not None:
            self.status.clear()
        self.out.write(text)
        self.out.flush()
