"""The grid `rex reach` solves: its size checked before any work, and its progress shown."""

from __future__ import annotations

import math
import sys
import time
from typing import TYPE_CHECKING

from rex_bt.errors import RexError
from rex_bt.world.units import format_count

if TYPE_CHECKING:
    from robot.clearance import Box

# Grid points per tool and heading. The closed form decides most in microseconds, but a grid
# lying along the reach boundary is IK at each point, ~4 ms when it fails: ~2 min at the limit.
MAX_REACH_CELLS = 30_000
PROGRESS_AFTER_S = 1.0  # say how far it got once a table takes longer than this
BAR_WIDTH = 30  # characters of the progress bar drawn on a terminal's stderr


def check_grid(box: Box, resolution_m: float) -> None:
    """Refuse a grid of more than MAX_REACH_CELLS points, naming the finest resolution allowed."""
    sizes = [hi - lo for lo, hi in zip(box.lo, box.hi, strict=True)]
    cells = math.prod(max(1, round(s / resolution_m)) for s in sizes)
    if cells > MAX_REACH_CELLS:
        finest = (math.prod(sizes) / MAX_REACH_CELLS) ** (1 / 3)
        raise RexError(
            f"--resolution {resolution_m:g}: the grid would have {format_count(cells)} points per "
            f"tool and heading; the limit is {format_count(MAX_REACH_CELLS)}: use a resolution of "
            f"at least {math.ceil(finest * 1000) / 1000:g} m"
        )


class Bar:
    """A progress bar redrawn in place on stderr once a table takes longer than a second.

    Only on a terminal: a pipe or file gets the per-table lines instead, never carriage
    returns, and stdout (the JSON) is never written to.
    """

    def __init__(self, total_cells: int) -> None:
        self.total, self.done, self.label = total_cells, 0, ""
        self.start = time.monotonic()
        self.tty = sys.stderr.isatty()
        self.drawn = False

    def row(self, cells: int) -> None:
        """Count a solved row and redraw the bar (terminal only)."""
        self.done += cells
        elapsed = time.monotonic() - self.start
        if self.tty and elapsed > PROGRESS_AFTER_S:
            filled = BAR_WIDTH * self.done // max(1, self.total)
            sys.stderr.write(f"\rrex reach [{'#' * filled}{'.' * (BAR_WIDTH - filled)}] "
                             f"{100 * self.done // max(1, self.total):3d} % {self.label:<14} "
                             f"{elapsed:.0f} s")
            sys.stderr.flush()
            self.drawn = True

    def job(self, k: int, jobs: int, label: str) -> None:
        """A new tool and heading starts: name it (a line when stderr is not a terminal)."""
        self.label = label
        elapsed = time.monotonic() - self.start
        if not self.tty and elapsed > PROGRESS_AFTER_S:
            print(f"rex reach: {k}/{jobs} done, now {label} ({elapsed:.0f} s)", file=sys.stderr,
                  flush=True)

    def close(self) -> None:
        """End the bar's line so what follows starts clean."""
        if self.drawn:
            sys.stderr.write("\n")
            sys.stderr.flush()
