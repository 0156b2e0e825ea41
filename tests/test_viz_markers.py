"""Scene markers: the closest approach joins the nearest points and is redrawn only when closer."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from rex_bt.viz.markers import CLOSEST_PATH, TRAIL_MOTIONS, TRAIL_PATH, Markers, nearest_points
from rex_bt.world.geometry import Cuboid


class _Sink:
    def __init__(self) -> None:
        self.calls: list[tuple[str, str, float]] = []
        self.vis: Any = None

    def define(self, path: str, geometry: Any, material: Any, t_s: float) -> None:
        self.calls.append(("define", path, t_s))

    def replace(self, path: str, geometry: Any, material: Any, t_s: float) -> None:
        self.calls.append(("replace", path, t_s))

    def pose(self, path: str, matrix: Any, t_s: float, *, hold: bool = True) -> None:
        self.calls.append(("pose", path, t_s))

    def visible(self, path: str, on: bool, t_s: float) -> None:
        self.calls.append(("visible", path, t_s))


def test_nearest_points_are_as_far_apart_as_the_boxes() -> None:
    """The two points lie on the boxes and their distance is the boxes' distance."""
    a, b = Cuboid((0, 0, 0), (1, 1, 1)), Cuboid((2, 0.5, -3), (3, 2, -2))
    pa, pb = nearest_points(a, b)
    assert a.contains_point(pa) and b.contains_point(pb)
    assert float(np.linalg.norm(np.subtract(pa, pb))) == pytest.approx(a.distance_to(b))


def test_closest_approach_is_redrawn_only_when_a_pass_comes_closer() -> None:
    """Three passes at 1.0, 0.5 and 0.8 m from the truth redraw the marker twice."""
    sink = _Sink()
    markers = Markers(sink)
    truth = {"pipe": Cuboid((0, 0, -1), (1, 1, -0.9))}
    for t, gap in ((1.0, 1.0), (2.0, 0.5), (3.0, 0.8)):
        markers.primary_pass(Cuboid((0, 0, -0.9 + gap), (1, 1, -0.8 + gap)), truth, t)
    assert [c for c in sink.calls if c[1] == CLOSEST_PATH] == [
        ("replace", CLOSEST_PATH, 1.0), ("replace", CLOSEST_PATH, 2.0)]
    assert markers.closest_m == pytest.approx(0.5)
    markers.strike(3.5)
    assert ("define", "markers/strikes/s1", 3.5) in sink.calls


def test_trail_keeps_the_latest_motions() -> None:
    """The trail holds at most TRAIL_MOTIONS motions and is re-sent with each."""
    sink = _Sink()
    markers = Markers(sink)
    for k in range(TRAIL_MOTIONS + 2):
        markers.motion(np.array([[k, 0.0, 0.0], [k, 1.0, 0.0], [k, 1.0, 1.0]]), float(k))
    assert len(markers.trail) == TRAIL_MOTIONS
    assert [c[2] for c in sink.calls if c[1] == TRAIL_PATH] == [float(k) for k in range(6)]
