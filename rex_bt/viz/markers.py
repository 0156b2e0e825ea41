"""Markers over the scene: the tool's recent trail, the closest approach, the strikes.

The trail is the tool tip's path over the last few motions; the closest approach is a red line
between the nearest points of the primary's swept box and a true object, redrawn whenever a pass
comes closer; a pass that struck a true object leaves its swept box in red. Geometry that
changes goes through `Sink.replace`, which the recording turns into swapped versions.
"""

from __future__ import annotations

import math
from collections import deque

import meshcat.geometry as g
import numpy as np
import numpy.typing as npt

from rex_bt.viz import palette
from rex_bt.viz.scene import Sink, box_matrix
from rex_bt.world.geometry import Cuboid

TRAIL_MOTIONS = 4  # the trail shows the tip's path over this many latest motions
TRAIL_PATH, CLOSEST_PATH = "markers/trail", "markers/closest"


def nearest_points(a: Cuboid, b: Cuboid) -> tuple[list[float], list[float]]:
    """A pair of nearest points of two boxes (per axis: the overlap's middle, else facing ends)."""
    pa, pb = [], []
    for lo_a, hi_a, lo_b, hi_b in zip(a.lo, a.hi, b.lo, b.hi, strict=True):
        if hi_a < lo_b:
            pa.append(hi_a)
            pb.append(lo_b)
        elif hi_b < lo_a:
            pa.append(lo_a)
            pb.append(hi_b)
        else:
            mid = (max(lo_a, lo_b) + min(hi_a, hi_b)) / 2.0
            pa.append(mid)
            pb.append(mid)
    return pa, pb


def _line(points: npt.NDArray[np.float32], color: int, *, pairs: bool) -> g.Object:
    geometry = g.PointsGeometry(points.T)
    material = g.LineBasicMaterial(color=color, linewidth=2)
    return g.LineSegments(geometry, material) if pairs else g.Line(geometry, material)


class Markers:
    """Keeps the markers' state; the listener feeds it motions and reports."""

    def __init__(self, sink: Sink) -> None:
        self.sink = sink
        self.trail: deque[npt.NDArray[np.float64]] = deque(maxlen=TRAIL_MOTIONS)
        self.closest_m = math.inf
        self.strikes = 0
        self._last_primary: Cuboid | None = None
        # what the scene's labels say: (simulated s, meshcat path, text, site position [m])
        self.labels: list[tuple[float, str, str, list[float]]] = []
        self.clearances: list[tuple[float, float]] = []  # each primary pass's, to the truth [m]

    def motion(self, tips_m: npt.NDArray[np.float64], t_s: float, tool: str = "") -> None:
        """A motion's tool-tip path (N x 3, site frame): the trail now ends with it.

        The trail takes the colour of the tool that made its latest motion (the registry's).
        """
        if len(tips_m) < 2:
            return
        self.trail.append(tips_m)
        segments = np.concatenate([np.repeat(p, 2, axis=0)[1:-1] for p in self.trail])
        colour = palette.TOOL_TRAIL.get(tool, palette.TRAIL)
        self.sink.replace(TRAIL_PATH, _line(segments.astype(np.float32), colour,
                                            pairs=True), None, t_s)

    def primary_pass(self, swept: Cuboid, truth: dict[str, Cuboid], t_s: float) -> None:
        """A primary pass's swept box: redraw the closest approach if it came closer."""
        self._last_primary = swept
        if not truth:
            return
        box = min(truth.values(), key=swept.distance_to)
        distance = swept.distance_to(box)
        self.clearances.append((t_s, distance))
        if distance >= self.closest_m:
            return
        self.closest_m = distance
        a, b = nearest_points(swept, box)
        points = np.array([a, b], dtype=np.float32)
        self.sink.replace(CLOSEST_PATH, _line(points, palette.CLOSEST, pairs=True),
                          None, t_s)
        mid = [round((u + v) / 2, 4) for u, v in zip(a, b, strict=True)]
        self.labels.append((t_s, CLOSEST_PATH, f"closest approach {distance:.3f} m", mid))

    def strike(self, t_s: float, what: str = "buried object") -> None:
        """The last primary pass struck a true object: leave its swept box in red."""
        if self._last_primary is None:
            return
        self.strikes += 1
        path = f"markers/strikes/s{self.strikes}"
        box = palette.OrderedMesh(g.Box([1.0, 1.0, 1.0]),
                                  palette.translucent(palette.STRIKE, 0.55), palette.ORDER_DOMAIN)
        self.sink.define(path, box, None, t_s)
        self.sink.pose(path, box_matrix(self._last_primary), t_s)
        top = [*self._last_primary.center[:2], self._last_primary.hi[2]]
        minutes, seconds = divmod(round(t_s), 60)
        self.labels.append((t_s, path, f"strike: {what} at {minutes // 60}:{minutes % 60:02d}:"
                                       f"{seconds:02d}", [round(v, 4) for v in top]))
