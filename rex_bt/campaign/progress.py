"""A campaign's progress on stderr, from its first second: a bar on a terminal, lines off one.

`bar` redraws one line in place (runs done, rate, time left); `lines` writes a plain line every
few seconds (a log file, CI, `2> file`), never a carriage return. Both start at once, with the
phase the campaign is in (generating worlds, starting workers), and are redrawn by a timer
thread too, so that a campaign whose first run takes 15 s is not silent for 15 s. `off` (from
--quiet) writes nothing.
"""

from __future__ import annotations

import sys
import threading
import time
from typing import Literal, TextIO

Mode = Literal["bar", "lines", "off"]
BAR_EVERY_S = 1.0  # a terminal's bar is redrawn at least this often
LINE_EVERY_S = 5.0  # off a terminal, a line this often


def _clock(seconds: float) -> str:
    s = max(0, round(seconds))
    return f"{s // 3600}:{s % 3600 // 60:02d}:{s % 60:02d}"


class Progress:
    """`done/total` with a bar, rate and time left, on a timer as well as on each run."""

    def __init__(self, total: int, *, mode: Mode, stream: TextIO | None = None,
                 width: int = 30, every_s: float | None = None):
        self.total = total
        self.mode: Mode = mode
        self.stream = stream if stream is not None else sys.stderr
        self.width = width
        self.every_s = every_s if every_s is not None else (
            BAR_EVERY_S if mode == "bar" else LINE_EVERY_S)
        self.done = 0
        self.failed = 0
        self.phase = "starting"
        self._start = time.monotonic()
        self._last_draw = 0.0
        self._drawn_done = -1  # the count the last draw showed
        self._lock = threading.Lock()
        self._stop = threading.Event()
        self._timer: threading.Thread | None = None

    def line(self, now: float | None = None) -> str:
        """Render the progress as it stands now."""
        elapsed = (time.monotonic() if now is None else now) - self._start
        share = self.done / self.total if self.total else 1.0
        filled = int(self.width * share)
        rate = self.done / elapsed if elapsed > 0 else 0.0
        left = _clock((self.total - self.done) / rate) if rate > 0 else "?"
        failed = f", {self.failed} failed" if self.failed else ""
        phase = f" ({self.phase})" if self.phase else ""
        return (f"[{'#' * filled}{'.' * (self.width - filled)}] {self.done}/{self.total} "
                f"{100 * share:3.0f}%  {rate:.2f} runs/s  {_clock(elapsed)} elapsed, "
                f"{left} left{failed}{phase}")

    def start(self, phase: str) -> None:
        """Say where the campaign is now, and keep saying it until `close`."""
        self.phase = phase
        if self.mode == "off":
            return
        self._draw(force=True)
        if self._timer is None:
            self._timer = threading.Thread(target=self._tick, name="campaign-progress",
                                           daemon=True)
            self._timer.start()

    def set_phase(self, phase: str) -> None:
        """The campaign moved on (`running`, `summarising`): shown on the next draw."""
        self.phase = phase

    def advance(self, failed: bool = False) -> None:
        """Count one finished run; the bar redraws (ten times a second at most), lines wait."""
        self.done += 1
        self.failed += int(failed)
        self._draw(force=self.done == self.total)

    def close(self) -> None:
        """Stop the timer and end the progress with its last state."""
        self._stop.set()
        if self._timer is not None:
            self._timer.join()
            self._timer = None
        if self.mode != "off" and self._drawn_done != self.done:  # the last state, once
            self._draw(force=True)
        if self.mode == "bar" and self._drawn_done >= 0:
            with self._lock:
                self.stream.write("\n")
                self.stream.flush()
        self.mode = "off"

    def _tick(self) -> None:
        while not self._stop.wait(self.every_s):
            self._draw(force=True)

    def _draw(self, force: bool) -> None:
        with self._lock:
            now = time.monotonic()
            if self.mode == "off":
                return
            if self.mode == "bar" and (force or now - self._last_draw > 0.1):
                self.stream.write("\r" + self.line(now) + "\x1b[K")
            elif self.mode == "lines" and force:
                self.stream.write(f"rex campaign: {self.line(now)}\n")
            else:
                return
            self.stream.flush()
            self._last_draw, self._drawn_done = now, self.done
