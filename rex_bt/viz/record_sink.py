"""A `Sink` that keeps every change with its simulated time and bakes them into an Animation.

Objects are defined once in a `RecordingWindow`; what changes over time (pose, scale, visibility)
becomes keyframe tracks. Meshcat cannot animate geometry, so a replaced object (a soil column)
keeps its first version in the scene and its later ones as packed `set_object` commands with
their times (`versions_json`); the page swaps the current one in as its clock moves, so the
scene tree holds one node per column.
"""

from __future__ import annotations

import base64
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import meshcat
import meshcat.geometry as g
import numpy as np
import numpy.typing as npt
import pinocchio as pin
from meshcat.animation import Animation, AnimationClip
from meshcat.commands import SetObject

from rex_bt.viz.recording import RecordingWindow, pack

Matrix = npt.NDArray[np.float64]
HOLD_S = 1e-3  # a jump is drawn as two keys this far apart [animation s]
Stamp = tuple[float, int]  # (simulated s, tick): a tick's beat at one instant places the key
AnimTime = Callable[[Stamp], float]


@dataclass
class _Tracks:
    visible: list[tuple[Stamp, bool]] = field(default_factory=list)
    poses: list[tuple[Stamp, Matrix, bool]] = field(default_factory=list)


def decompose(matrix: Matrix) -> tuple[list[float], list[float], list[float]]:
    """Position, quaternion (x, y, z, w as three.js wants) and scale of a scaled rigid 4x4."""
    scale = np.linalg.norm(matrix[:3, :3], axis=0)
    rot = matrix[:3, :3] / np.where(scale > 0, scale, 1.0)
    x, y, z, w = pin.Quaternion(rot).coeffs()  # C++, a hundred times tf's eigh-based one
    return ([round(float(v), 5) for v in matrix[:3, 3]],
            [round(float(v), 5) for v in (x, y, z, w)],
            [round(float(v), 5) for v in scale])


class RecordSink:
    """Records the scene for an offline page; `bake(time_map)` adds the animation."""

    def __init__(self) -> None:
        self.window = RecordingWindow()
        self.vis = meshcat.Visualizer(window=self.window)
        self._tracks: dict[str, _Tracks] = {}
        self._versions: dict[str, list[tuple[Stamp, str | None]]] = {}
        self.tick = -1  # the tick of the event being drawn (-1: before the run, or unknown)

    def _stamp(self, t_s: float) -> Stamp:
        return (t_s, self.tick)

    def _t(self, path: str) -> _Tracks:
        return self._tracks.setdefault(path, _Tracks())

    def define(self, path: str, geometry: g.Geometry | g.Object,
               material: g.Material | None, t_s: float) -> None:
        """Create the object; hidden before `t_s`."""
        self.vis[path].set_object(geometry, material)
        tracks = self._t(path)
        if (t_s > 0 or self.tick > 0) and not tracks.visible:
            tracks.visible.append(((0.0, -1), False))
        tracks.visible.append((self._stamp(t_s), True))

    def replace(self, path: str, geometry: g.Geometry | g.Object | None,
                material: g.Material | None, t_s: float) -> None:
        """Show a new version of `path` from `t_s` (None: nothing there from then on)."""
        versions = self._versions.setdefault(path, [])
        if not versions:
            if geometry is None:
                geometry, material = g.Box([1e-4, 1e-4, 1e-4]), None  # a placeholder node
            self.vis[path].set_object(geometry, material)
        packed = None
        if geometry is not None:
            command = SetObject(geometry, material, self.vis[path].path).lower()
            packed = base64.b64encode(pack(command)).decode("ascii")
        versions.append((self._stamp(t_s), packed))

    def versions_json(self, anim_time: AnimTime) -> dict[str, list[Any]]:
        """{meshcat path: [[animation s, base64 set_object or None], ...]} for replaced objects."""
        out: dict[str, list[Any]] = {}
        for path, versions in self._versions.items():
            if (len(versions) == 1 and versions[0][1] is not None
                    and anim_time(versions[0][0]) <= 0.0):
                continue  # there from the start, as the scene defines it: nothing to swap
            keyed = _last_per_time(sorted(versions, key=lambda k: k[0]), anim_time)
            out[self.vis[path].path.lower()] = [[t, v] for t, v in keyed]
        return out

    def pose(self, path: str, matrix: Matrix, t_s: float, *, hold: bool = True) -> None:
        """Keep the pose; the first one is also the node's static transform."""
        tracks = self._t(path)
        if not tracks.poses:
            self.vis[path].set_transform(matrix)
        tracks.poses.append((self._stamp(t_s), np.array(matrix, dtype=float), hold))

    def visible(self, path: str, on: bool, t_s: float) -> None:
        """Keep the visibility change."""
        self._t(path).visible.append((self._stamp(t_s), on))

    def bake(self, anim_time: AnimTime) -> Animation:
        """Keyframe tracks for every node that changes, times mapped by `anim_time` [s -> s]."""
        animation = Animation(default_framerate=1)  # fps 1: a key's "frame" is in seconds
        for path, tracks in self._tracks.items():
            clip = AnimationClip(fps=1)
            self._bake_visible(path, tracks, clip, anim_time)
            self._bake_poses(tracks, clip, anim_time)
            if clip.tracks:
                animation.clips[self.vis[path].path] = clip
        return animation

    def _bake_visible(self, path: str, tracks: _Tracks, clip: AnimationClip,
                      anim_time: AnimTime) -> None:
        keys = sorted(tracks.visible, key=lambda k: k[0])  # stable: later calls win at one time
        values = {on for _, on in keys}
        if values == {False}:
            self.vis[path].set_property("visible", False)
        if len(values) < 2:
            return
        last: bool | None = None
        for t_s, on in _last_per_time(keys, anim_time):
            if on != last:
                clip.set_property(t_s, "visible", "boolean", on)
                last = on

    def _bake_poses(self, tracks: _Tracks, clip: AnimationClip,
                    anim_time: AnimTime) -> None:
        if len(tracks.poses) < 2:
            return
        keys = sorted(tracks.poses, key=lambda k: k[0])
        timed = [(t, decompose(m), h) for t, (_, m, h) in
                 _last_per_time([(t, (t, m, h)) for t, m, h in keys], anim_time)]
        # only the parts that change get a track (arm links never scale, boxes never turn)
        varies = [len({repr(p[i]) for _, p, _ in timed}) > 1 for i in range(3)]
        if not any(varies):
            return
        previous: _Parts | None = None
        prev_t = -1.0
        for t_anim, parts, hold in timed:
            if previous is not None and parts == previous:
                continue
            if hold and previous is not None and t_anim - HOLD_S > prev_t:
                _key(clip, t_anim - HOLD_S, previous, varies)
            _key(clip, t_anim, parts, varies)
            previous, prev_t = parts, t_anim


_Parts = tuple[list[float], list[float], list[float]]
_TRACKS = (("position", "vector3"), ("quaternion", "quaternion"), ("scale", "vector3"))


def _key(clip: AnimationClip, t: float, parts: _Parts, varies: list[bool]) -> None:
    for (name, jstype), value, on in zip(_TRACKS, parts, varies, strict=True):
        if on:
            clip.set_property(t, name, jstype, value)


def _last_per_time(keys: list[tuple[Stamp, Any]],
                   anim_time: AnimTime) -> list[tuple[float, Any]]:
    """Keys in animation time, keeping only the last of those that land on one instant."""
    out: list[tuple[float, Any]] = []
    for t_s, value in keys:
        t = round(anim_time(t_s), 4)
        if out and out[-1][0] == t:
            out[-1] = (t, value)
        else:
            out.append((t, value))
    return out
