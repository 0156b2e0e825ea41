"""`rex run` options for the viewer, and the session that starts and stops it.

The run command adds `add_viz_arguments(parser)` and wraps its run in
`with viz_session(args, holder) as listeners:`, passing `listeners` to `run_scenario` and
putting the result in `holder.result` before the block ends; the HTML is written then.
"""

from __future__ import annotations

import argparse
import contextlib
import sys
import time
from collections.abc import Iterator
from contextlib import ExitStack, contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from rex_bt.errors import RexError
from rex_bt.record.events import Listener
from rex_bt.record.results import RunResult

if TYPE_CHECKING:  # meshcat costs a quarter second to import: only when a viewer is asked for
    from rex_bt.viz.recorder import Recorder

DEFAULT_SPEED = 10.0


@dataclass
class ResultHolder:
    """Where the run command leaves the result for the recording's panel."""

    result: RunResult | None = None


def add_viz_arguments(parser: argparse.ArgumentParser) -> None:
    """Add --viz, --speed, --zmq-url, --html, --plot and --hold."""
    group = parser.add_argument_group("viewer")
    group.add_argument("--viz", action="store_true",
                       help="show the run live in meshcat (prints the URL to open)")
    group.add_argument("--speed", type=float, default=DEFAULT_SPEED, metavar="X",
                       help=f"live view at X times real time (default {DEFAULT_SPEED:g})")
    group.add_argument("--zmq-url", default=None, metavar="URL",
                       help="use the meshcat server at URL (e.g. tcp://127.0.0.1:6000) "
                            "instead of starting one")
    group.add_argument("--html", default=None, metavar="FILE",
                       help="write the whole run as one offline HTML animation to FILE")
    group.add_argument("--plot", default=None, metavar="FILE",
                       help="write a PNG timeline (tools, volume removed, clearance) to FILE")
    group.add_argument("--hold", action=argparse.BooleanOptionalAction, default=None,
                       help="with --viz: keep serving the finished run until Ctrl-C "
                            "(default: when run from a terminal)")


def _result_of(holder: Any) -> RunResult | None:
    if isinstance(holder, RunResult):
        return holder
    if isinstance(holder, list | tuple):
        return next((r for r in reversed(holder) if isinstance(r, RunResult)), None)
    if isinstance(holder, dict):
        value = holder.get("result")
        return value if isinstance(value, RunResult) else None
    value = getattr(holder, "result", None)
    return value if isinstance(value, RunResult) else None


def _hold(args: argparse.Namespace) -> bool:
    """Keep the live view after the run: --hold, --no-hold, or when stdin is a terminal."""
    hold = getattr(args, "hold", None)
    if hold is None:
        return bool(sys.stdin is not None and sys.stdin.isatty())
    return bool(hold)


@contextmanager
def viz_session(args: argparse.Namespace, result_holder: Any = None) -> Iterator[list[Listener]]:
    """Listeners for the options given; servers stopped and the HTML written on the way out."""
    viz, html = bool(getattr(args, "viz", False)), getattr(args, "html", None)
    plot = getattr(args, "plot", None)
    speed = float(getattr(args, "speed", DEFAULT_SPEED))
    if viz and not speed > 0:
        raise RexError(f"--speed must be > 0, got {speed:g}")
    for flag, value in (("--html", html), ("--plot", plot)):
        if value is not None and not Path(value).resolve().parent.is_dir():
            raise RexError(f"{flag} {value}: directory {Path(value).resolve().parent} "
                           "does not exist")
    listeners: list[Listener] = []
    recorder: Recorder | None = None
    with ExitStack() as stack:
        if viz:
            from rex_bt.viz.live import LiveServer, LiveViewer

            server = stack.enter_context(LiveServer(getattr(args, "zmq_url", None)))
            print(f"rex: meshcat viewer at {server.url}", file=sys.stderr, flush=True)
            assert server.vis is not None
            listeners.append(LiveViewer(server.vis, speed))
        if html is not None:
            from rex_bt.viz.recorder import Recorder

            recorder = Recorder()
            listeners.append(recorder)
        plotter = None
        if plot is not None:
            from rex_bt.viz.plot import PlotListener

            plotter = PlotListener()
            listeners.append(plotter)
        yield listeners
        if recorder is not None and html is not None:
            try:
                size = recorder.write(html, _result_of(result_holder), recorder.site)
            except OSError as err:  # /dev/full, a /proc file: one line, not a traceback
                raise RexError(f"--html {html}: cannot write: {err.strerror or err}") from None
            print(f"rex: wrote {html} ({size / 1e6:.1f} MB)", file=sys.stderr, flush=True)
        if plotter is not None and plot is not None:
            from rex_bt.viz.plot import write_plot

            result = _result_of(result_holder)
            title = "REX run" if result is None else (
                f"REX run: {result.world}, strategy {result.strategy}: {result.outcome}")
            write_plot(plot, plotter, title)
            print(f"rex: wrote {plot}", file=sys.stderr, flush=True)
        if viz and _hold(args):
            print(f"rex: the run has ended; its view stays at {server.url} until Ctrl-C",
                  file=sys.stderr, flush=True)
            with contextlib.suppress(KeyboardInterrupt):
                while True:
                    time.sleep(0.5)
