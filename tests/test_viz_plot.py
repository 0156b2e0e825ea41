"""`rex run --plot`: the timeline is drawn from the run's events, matplotlib only when asked."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

import pytest

from rex_bt.interface import TimedMotion
from rex_bt.record.event_kinds import MotionEvent, ReportEvent
from rex_bt.record.events import Event
from rex_bt.viz.plot import PlotListener, write_plot
from rex_bt.world.geometry import Cuboid

ROOT = Path(__file__).resolve().parents[1]


def _motion(tool: str, t0_s: float, x0: float) -> Event:
    """A 5 s motion of `tool` from `t0_s`, sweeping a 10 cm box from x = `x0`."""
    motion = TimedMotion(tool, 5.0, (0.0, 5.0), ((0.0,), (0.0,)))
    return Event(t0_s, 0, MotionEvent(motion, t0_s, Cuboid((x0, 0.0, -0.1), (x0 + 0.1, 0.1, 0.0))))


def _work(t_s: float, removed_m3: float) -> Event:
    return Event(t_s, 0, ReportEvent("work", (), removed_m3=removed_m3, contacts=0, strikes=0,
                                     halted=False))


def test_plot_keeps_tools_volume_and_clearance_and_writes_a_png(tmp_path: Path) -> None:
    """Primary passes' clearance is the swept box's distance to the truth; the PNG is written."""
    plot = PlotListener()
    truth = {"pipe": Cuboid((1.0, 0.0, -0.5), (1.2, 1.0, -0.4))}
    plot.attach(truth=SimpleNamespace(true_object_bounds=lambda: truth))  # type: ignore[arg-type]
    plot(Event.of(0.0, 0, "step", {"n": 1, "activity": "start", "region": "", "reason": "",
                                   "rule": "", "domain": None, "heading": None}))
    plot(_motion("scanner", 10.0, 0.0))
    plot(_motion("primary", 20.0, 0.5))
    plot(_work(25.0, 0.25))
    plot(_motion("primary", 30.0, 0.8))
    plot(_work(35.0, 0.5))
    assert [t for t, _, _ in plot.spans] == ["scanner", "primary", "primary"]
    assert plot.removed == [(25.0, 0.25), (35.0, 0.75)]
    assert [t for t, _ in plot.clearance] == [20.0, 30.0]  # the scanner never counts
    assert plot.clearance[1][1] == pytest.approx(truth["pipe"].distance_to(
        Cuboid.from_bounds(0.8, 0.9, 0.0, 0.1, -0.1, 0.0)))
    png = write_plot(tmp_path / "run.png", plot)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_matplotlib_is_imported_only_to_draw() -> None:
    """Loading the run command and the plot module does not import matplotlib."""
    code = ("import sys, rex_bt.commands.run, rex_bt.viz.plot, rex_bt.commands.viz_options; "
            "print('matplotlib' in sys.modules)")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          cwd=ROOT, env={"PYTHONPATH": str(ROOT)}, check=True, timeout=60)
    assert done.stdout.strip() == "False"
