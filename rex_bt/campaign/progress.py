"""A one-line progress bar on stderr with runs/s and an estimate of the time left."""

from __future__ import annotations

import sys
import time
from typing import TextIO


def _clock(seconds: float) -> str:
    s = max(0, round(seconds))
    return f"{s // 3600}:{s % 3600 // 60:02d}:{s % 60:02d}"


class Progress:
    """`done/total` with a bar, rate and time left; silent unless enabled."""

    def __init__(self, total: int, *, enabled: bool, stream: TextIO | None = None,
                 width: int = 30):
        self.total = total
        self.enabled = enabled and total > 0
        self.stream = stream if stream is not None else sys.stderr
        self.width = width
        self.done = 0
        self.failed = 0
        self._start = time.monotonic()
        self._last_draw = 0.0

    def line(self, now: float | None = None) -> str:
        """Render the bar as it stands now."""
        elapsed = (time.monotonic() if now is None else now) - self._start
        share = self.done / self.total if self.total else 1.0
        filled = int(self.width * share)
        rate = self.done / elapsed if elapsed > 0 else 0.0
        left = _clock((self.total - self.done) / rate) if rate > 0 else "?"
        failed = f", {self.failed} failed" if self.failed else ""
        return (f"[{'#' * filled}{'.' * (self.width - filled)}] {self.done}/{self.total} "
                f"{100 * share:3.0f}%  {rate:.2f} runs/s  {_clock(elapsed)} elapsed, "
                f"{left} left{failed}")

    def advance(self, failed: bool = False) -> None:
        """Count one finished run and redraw (at most ten times a second, always at the end)."""
        self.done += 1
        self.failed += int(failed)
        now = time.monotonic()
        if self.enabled and (now - self._last_draw > 0.1 or self.done == self.total):
            self._last_draw = now
            self.stream.write("\r" + self.line(now) + "\x1b[K")
            self.stream.flush()

    def close(self) -> None:
        """End the bar's line."""
        if self.enabled and self.done:
            self.stream.write("\n")
            self.stream.flush()
            self.enabled = False
