"""The live view: a meshcat server (ours or one at --zmq-url) animating the run as it happens.

`LiveServer` owns the server process: meshcat 0.3.2's `close()` is broken and SIGTERM would
orphan the server, so we kill the process ourselves and turn SIGTERM into `SystemExit` while it
runs. `LiveViewer` paces the events: it sleeps by simulated-time difference / speed and plays
each planned trajectory at that speed.
"""

from __future__ import annotations

import contextlib
import os
import select
import signal
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path
from types import FrameType, TracebackType
from typing import Any

import meshcat
import meshcat.geometry as g
import meshcat.visualizer
import numpy as np
import numpy.typing as npt
import zmq

from rex_bt.errors import RexError
from rex_bt.record.event_kinds import MotionEvent
from rex_bt.viz.listener import SceneListener

FRAME_S = 1.0 / 30.0  # wall-clock period of arm updates while a trajectory plays
MAX_LAG_S = 0.5  # further behind than this, the view skips ahead instead of rushing
CONNECT_TIMEOUT_MS = 3000


class LiveSink:
    """Draws straight into a meshcat server."""

    def __init__(self, vis: meshcat.Visualizer) -> None:
        self.vis = vis

    def define(self, path: str, geometry: g.Geometry | g.Object,
               material: g.Material | None, t_s: float) -> None:
        """Create the object now."""
        if material is None:
            self.vis[path].set_object(geometry)
        else:
            self.vis[path].set_object(geometry, material)

    def replace(self, path: str, geometry: g.Geometry | g.Object | None,
                material: g.Material | None, t_s: float) -> None:
        """Overwrite the object at `path` (hide it when there is nothing left)."""
        if geometry is None:
            self.vis[path].set_property("visible", False)
            return
        self.define(path, geometry, material, t_s)
        self.vis[path].set_property("visible", True)

    def pose(self, path: str, matrix: npt.NDArray[np.float64], t_s: float, *,
             hold: bool = True) -> None:
        """Move the node now."""
        self.vis[path].set_transform(matrix)

    def visible(self, path: str, on: bool, t_s: float) -> None:
        """Show or hide the node now."""
        self.vis[path].set_property("visible", on)


def check_server(zmq_url: str, timeout_ms: int = CONNECT_TIMEOUT_MS) -> str:
    """The web URL of the meshcat server at `zmq_url`, or RexError if none answers in time."""
    sock: Any = zmq.Context.instance().socket(zmq.REQ)
    sock.setsockopt(zmq.LINGER, 0)
    try:
        sock.connect(zmq_url)
        sock.send(b"url")
        if not sock.poll(timeout_ms):
            raise RexError(f"no meshcat server answered at {zmq_url} within {timeout_ms} ms; "
                           "start one with `meshcat-server` or leave out --zmq-url")
        return sock.recv().decode("utf-8")
    except zmq.ZMQError as err:
        raise RexError(f"cannot reach a meshcat server at {zmq_url}: {err}") from err
    finally:
        sock.close()


def start_local_server(timeout_s: float = 20.0) -> tuple[subprocess.Popen[bytes], str]:
    """Start our meshcat server (127.0.0.1 only, dies with us); the process and its zmq URL."""
    root = str(Path(__file__).resolve().parents[2])  # so the child imports this rex_bt
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(
        p for p in (root, os.environ.get("PYTHONPATH", "")) if p)}
    proc = subprocess.Popen(
        [sys.executable, "-u", "-m", "rex_bt.viz.meshcat_server", "--parent", str(os.getpid())],
        stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, env=env)
    assert proc.stdout is not None
    deadline = time.monotonic() + timeout_s
    line = b""
    while not line.startswith(b"zmq_url="):
        left = deadline - time.monotonic()
        if left <= 0 or not select.select([proc.stdout], [], [], left)[0]:
            proc.kill()
            raise RexError(f"the meshcat server did not start within {timeout_s:.0f} s")
        line = proc.stdout.readline()
        if not line and proc.poll() is not None:
            raise RexError(f"the meshcat server exited at start (status {proc.returncode})")
    return proc, line.decode().strip().removeprefix("zmq_url=")


def _raise_exit(signum: int, frame: FrameType | None) -> None:
    raise SystemExit(128 + signum)


class LiveServer:
    """A meshcat server for the length of a `with` block: started (or joined), then stopped."""

    def __init__(self, zmq_url: str | None = None) -> None:
        self.zmq_url = zmq_url
        self.vis: meshcat.Visualizer | None = None
        self.url = ""
        self._previous_sigterm: Any = None

    def __enter__(self) -> LiveServer:
        if self.zmq_url is not None:
            self.url = check_server(self.zmq_url)
        proc, zmq_url = (None, self.zmq_url) if self.zmq_url is not None else start_local_server()
        try:
            with contextlib.redirect_stdout(sys.stderr):  # meshcat prints its URL on stdout
                window = meshcat.visualizer.ViewerWindow(zmq_url=zmq_url, start_server=False,
                                                         server_args=[])
        except BaseException:
            if proc is not None:
                proc.kill()
            raise
        window.server_proc = proc  # ours to stop
        self.vis = meshcat.Visualizer(window=window)
        self.url = self.vis.url()
        if self.zmq_url is not None:
            self.vis.delete()  # a joined server may hold an older scene
        with contextlib.suppress(ValueError):  # not the main thread: no handler, no harm
            self._previous_sigterm = signal.signal(signal.SIGTERM, _raise_exit)
        return self

    @property
    def owns_server(self) -> bool:
        """True when this process started the server (and so must stop it)."""
        return self.vis is not None and self.vis.window.server_proc is not None

    def stop(self) -> None:
        """Kill our server process (a joined one is left running); idempotent."""
        if self.vis is None:
            return
        proc = self.vis.window.server_proc
        if proc is not None and proc.poll() is None:
            proc.kill()
            with contextlib.suppress(Exception):
                proc.wait(timeout=5)
        with contextlib.suppress(Exception):
            self.vis.window.zmq_socket.close(linger=0)

    def __exit__(self, kind: type[BaseException] | None, err: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.stop()
        if self._previous_sigterm is not None:
            with contextlib.suppress(ValueError):
                signal.signal(signal.SIGTERM, self._previous_sigterm)
            self._previous_sigterm = None


class LiveViewer(SceneListener):
    """Shows the run at `speed` times real time: sleeps between events, plays trajectories."""

    def __init__(self, vis: meshcat.Visualizer, speed: float = 1.0, *,
                 clock: Callable[[], float] = time.monotonic,
                 sleep: Callable[[float], None] = time.sleep) -> None:
        if not speed > 0:
            raise RexError(f"--speed must be > 0, got {speed}")
        super().__init__(LiveSink(vis))
        self.speed = float(speed)
        self._clock, self._sleep = clock, sleep
        self._sim_s = 0.0  # simulated time shown so far
        self._anchor: tuple[float, float] | None = None  # (simulated, wall) at the last sync

    def advance_to(self, t_s: float) -> None:
        """Wait until simulated time `t_s` is due on the wall clock."""
        if t_s <= self._sim_s:
            return
        self._wait_for(t_s)
        self._sim_s = t_s

    def play(self, motion: MotionEvent) -> None:
        """Move the arm along the trajectory, one frame every FRAME_S of wall-clock time."""
        t0_s, duration_s = motion.t0_s, motion.motion.duration_s
        self.advance_to(t0_s)
        times = np.asarray(motion.motion.times_s)
        qs = np.asarray(motion.motion.q)
        step_s = FRAME_S * self.speed
        t = 0.0
        while t < duration_s:
            self._show(times, qs, t, t0_s)
            t += step_s
            self._wait_for(t0_s + min(t, duration_s))
        self.scene.robot_pose(qs[-1], motion.end_s)
        self._sim_s = max(self._sim_s, motion.end_s)

    def _show(self, times: npt.NDArray[np.float64], qs: npt.NDArray[np.float64], t: float,
              t0_s: float) -> None:
        q = np.array([np.interp(t, times, qs[:, j]) for j in range(qs.shape[1])])
        self.scene.robot_pose(q, t0_s + t)

    def _wait_for(self, t_s: float) -> None:
        now = self._clock()
        if self._anchor is None:
            self._anchor = (self._sim_s, now)
        sim0, wall0 = self._anchor
        due = wall0 + (t_s - sim0) / self.speed
        if due > now:
            self._sleep(due - now)
        elif now - due > MAX_LAG_S:  # drawing fell behind: catch up by skipping, not rushing
            self._anchor = (t_s, now)
