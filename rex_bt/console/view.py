"""The console's page and its 3-D view (the viz package's scene drawn live into meshcat).

`console_page` inlines the SVG tree script (its own layout) into `page.html`, so the page
needs nothing from the network. `ConsoleView` draws the run as events arrive; the arm glides
along each planned motion in a thread of its own at the console's pace (never blocking the
run), and every meshcat message goes through one lock (a zmq socket is not thread-safe).
"""

from __future__ import annotations

import html
import threading
import time
from collections.abc import Callable
from importlib import resources

import meshcat
import meshcat.geometry as g
import numpy as np
import numpy.typing as npt

from rex_bt.record.event_kinds import MotionEvent
from rex_bt.viz.listener import SceneListener
from rex_bt.viz.live import FRAME_S, LiveSink
from rex_bt.viz.live_camera import live_preset, live_xray
from rex_bt.viz.page import legend_html


def console_page(viewer_url: str) -> str:
    """The console's HTML with the viewer's URL and its scripts inline."""
    viz = resources.files("rex_bt.viz")
    scripts = "\n".join(f"<script>{viz.joinpath(name).read_text(encoding='utf-8')}</script>"
                        for name in ("tree_view.js", "plots.js"))
    page = resources.files("rex_bt.console").joinpath("page.html").read_text(encoding="utf-8")
    return (page.replace("{{ viewer_url }}", html.escape(viewer_url, quote=True))
            .replace("{{ scripts }}", scripts).replace("{{ legend }}", legend_html()))


class LockedSink(LiveSink):
    """A live sink whose every drawing call holds `lock`; soil re-sent keeps the x-ray."""

    def __init__(self, vis: meshcat.Visualizer, lock: threading.RLock) -> None:
        super().__init__(vis)
        self.lock = lock
        self.xray = False

    def define(self, path: str, geometry: g.Geometry | g.Object,
               material: g.Material | None, t_s: float) -> None:
        """Create the object now."""
        with self.lock:
            super().define(path, geometry, material, t_s)

    def replace(self, path: str, geometry: g.Geometry | g.Object | None,
                material: g.Material | None, t_s: float) -> None:
        """Overwrite the object now."""
        with self.lock:
            super().replace(path, geometry, material, t_s)
            if self.xray and path.startswith("site/soil"):
                live_xray(self.vis, True)  # a re-sent column comes with its opaque material

    def pose(self, path: str, matrix: npt.NDArray[np.float64], t_s: float, *,
             hold: bool = True) -> None:
        """Move the node now."""
        with self.lock:
            super().pose(path, matrix, t_s, hold=hold)

    def visible(self, path: str, on: bool, t_s: float) -> None:
        """Show or hide the node now."""
        with self.lock:
            super().visible(path, on, t_s)


class ConsoleView(SceneListener):
    """The scene of `rex_bt.viz`, updated as events arrive; motions glide at `speed_of()`."""

    def __init__(self, vis: meshcat.Visualizer) -> None:
        self.vis = vis
        self._lock = threading.RLock()  # replace() calls define()
        super().__init__(LockedSink(vis, self._lock))
        self.speed_of: Callable[[], float] = lambda: 60.0
        self.camera_mode = "live"
        self._pending: MotionEvent | None = None
        self._wake = threading.Condition()
        self._closed = False
        self._thread = threading.Thread(target=self._animate, daemon=True, name="console-arm")
        self._thread.start()

    def view(self, camera: str | None = None, xray: bool | None = None) -> None:
        """The operator's camera preset (`PRESETS`) and soil x-ray, as the recording has them."""
        sink = self.scene.sink
        with self._lock:
            if camera is not None and self.camera:
                live_preset(self.vis, self.camera["presets"], camera, self.camera.get("floor_z"))
                self.camera_mode = camera
            if xray is not None and isinstance(sink, LockedSink):
                sink.xray = xray
                live_xray(self.vis, xray)

    def reset(self) -> None:
        """Clear the scene for a new run (the next `attach` draws it again)."""
        with self._wake:
            self._pending = None
        with self._lock:
            self.vis.delete()
        SceneListener.__init__(self, LockedSink(self.vis, self._lock))

    def close(self) -> None:
        """Stop the animation thread."""
        with self._wake:
            self._closed = True
            self._wake.notify_all()

    def play(self, motion: MotionEvent) -> None:
        """Hand the motion to the animation thread (the run thread never waits on drawing)."""
        with self._wake:
            self._pending = motion
            self._wake.notify_all()

    def _animate(self) -> None:
        while True:
            with self._wake:
                while self._pending is None and not self._closed:
                    self._wake.wait(0.5)
                if self._closed:
                    return
                motion, self._pending = self._pending, None
            assert motion is not None
            self._glide(motion)

    def _glide(self, event: MotionEvent) -> None:
        motion, t0_s = event.motion, event.t0_s
        times, qs = np.asarray(motion.times_s), np.asarray(motion.q)
        if not len(qs):
            return
        start = time.monotonic()
        while True:
            t = (time.monotonic() - start) * max(self.speed_of(), 1e-6)
            if t >= motion.duration_s or self._pending is not None or self._closed:
                break
            q = np.array([np.interp(t, times, qs[:, j]) for j in range(qs.shape[1])])
            self.scene.robot_pose(q, t0_s + t)
            time.sleep(FRAME_S)
        if self._pending is None:
            self.scene.robot_pose(qs[-1], t0_s + motion.duration_s)
