"""`rex run --plot FILE`: a PNG timeline of one run, drawn from its own events.

Three panels share the simulated-time axis: which tool works when (from the `motion` events),
the volume removed so far (from the `report` events of work passes), and the clearance of each
primary pass's swept box to the true objects (the quantity whose minimum the statistics call
`min clearance`). Matplotlib is imported only when the plot is written.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

from rex_bt.interface import DESTRUCTIVE_TOOLS
from rex_bt.record.event_kinds import MotionEvent, ReportEvent, StepEvent
from rex_bt.record.events import Event
from rex_bt.report.text import format_duration
from rex_bt.world.geometry import Cuboid
from robot.tools.registry import COLOURS, TOOLS, label_of

if TYPE_CHECKING:
    from rex_bt.oracle import TruthOracle

TOOL_ROWS = tuple(n for n, s in TOOLS.items() if s.fitted)  # every truck's tools, always shown
TOOL_COLOURS = COLOURS  # the registry's (robot.tools.registry)


def tool_rows(spans: list[tuple[str, float, float]]) -> tuple[str, ...]:
    """The timeline's rows: every truck's tools, then each other registered tool that worked."""
    used = {t for t, _, _ in spans}
    return (*TOOL_ROWS, *(n for n in TOOLS if n not in TOOL_ROWS and n in used))


@dataclass
class PlotListener:
    """Keeps what the plot needs: tool spans, removed volume, pass clearances, marks."""

    spans: list[tuple[str, float, float]] = field(default_factory=list)
    removed: list[tuple[float, float]] = field(default_factory=list)
    clearance: list[tuple[float, float]] = field(default_factory=list)
    steps: list[tuple[float, int]] = field(default_factory=list)
    truth: dict[str, Cuboid] = field(default_factory=dict)

    def attach(self, *, truth: TruthOracle | None, **_: object) -> None:
        """Read the true objects once (the clearance is measured against them; none: no truth)."""
        self.truth = dict(truth.true_object_bounds()) if truth is not None else {}

    def __call__(self, event: Event) -> None:
        """Take one event."""
        match event.payload:
            case MotionEvent(motion=motion, t0_s=t0, swept=swept):
                self.spans.append((motion.tool, t0, t0 + motion.duration_s))
                if motion.tool in DESTRUCTIVE_TOOLS and swept is not None and self.truth:
                    self.clearance.append(
                        (t0, min(swept.distance_to(b) for b in self.truth.values())))
            case ReportEvent(kind="work", removed_m3=removed_m3):
                total = (self.removed[-1][1] if self.removed else 0.0) + (removed_m3 or 0.0)
                self.removed.append((event.t_s, total))
            case StepEvent(n=n):
                self.steps.append((event.t_s, n))


def write_plot(path: str | Path, data: PlotListener, title: str = "REX run") -> Path:
    """Draw the three panels into a PNG at `path`."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax_tool, ax_vol, ax_clear) = plt.subplots(3, 1, figsize=(10, 6.5), sharex=True,
                                                     height_ratios=(1, 1.4, 1.4))
    minutes = 60.0
    rows = tool_rows(data.spans)
    for row, tool in enumerate(rows):
        bars = [(a / minutes, (b - a) / minutes) for t, a, b in data.spans if t == tool]
        ax_tool.broken_barh(bars, (row - 0.4, 0.8), color=TOOL_COLOURS[tool])
    ax_tool.set_yticks(range(len(rows)), [label_of(t) for t in rows])
    ax_tool.set_title(title, fontsize=11, pad=14)
    for t, n in data.steps:
        for ax in (ax_tool, ax_vol, ax_clear):
            ax.axvline(t / minutes, color="#999", lw=0.6, zorder=0)
        ax_tool.text(t / minutes, len(rows) - 0.4, str(n), fontsize=7, ha="center")
    if data.removed:
        ts, vs = zip(*data.removed, strict=True)
        ax_vol.step([t / minutes for t in ts], vs, where="post", color="#8a5030")
    ax_vol.set_ylabel("removed [m$^3$]")
    finite = [(t, c) for t, c in data.clearance if math.isfinite(c)]
    if finite:
        ts, cs = zip(*finite, strict=True)
        ax_clear.plot([t / minutes for t in ts], [c * 100 for c in cs], ".", ms=3,
                      color=TOOL_COLOURS["primary"])
        worst = min(finite, key=lambda p: p[1])
        ax_clear.annotate(f"closest {worst[1] * 100:.1f} cm at {format_duration(worst[0])}",
                          (worst[0] / minutes, worst[1] * 100), fontsize=8,
                          xytext=(5, 12), textcoords="offset points")
    ax_clear.set_ylabel("primary clearance [cm]")
    ax_clear.set_xlabel("simulated time [min]")
    fig.tight_layout()
    out = Path(path)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out
