"""Foxglove scene primitives of the run's geometry: boxes, outlines, soil meshes, lines [m, site].

Pure converters from the project's geometry (`Cuboid`, soil `Mesh`, point lists) to the Foxglove
SDK's message classes; `mcap_sink` decides what is drawn when. Colours are the viewer's palette.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

import numpy as np
from foxglove.messages import (
    Color,
    CubePrimitive,
    Duration,
    LinePrimitive,
    LinePrimitiveLineType,
    Point3,
    Pose,
    Quaternion,
    SceneEntity,
    SceneEntityDeletion,
    SceneUpdate,
    TextPrimitive,
    Timestamp,
    TriangleListPrimitive,
    Vector3,
)

from rex_bt.viz.soil_mesh import Mesh
from rex_bt.world.geometry import Cuboid

SITE_FRAME = "site"  # the site frame: z up, origin at a surface corner of the site
NS_PER_S = 1_000_000_000
_IDENTITY = Quaternion(x=0.0, y=0.0, z=0.0, w=1.0)


def ns_of(t_s: float) -> int:
    """MCAP time [ns] of simulated time `t_s`, rounded as the log rounds it (6 decimals)."""
    return round(round(t_s, 6) * NS_PER_S)


def stamp(t_s: float) -> Timestamp:
    """A message timestamp of simulated time `t_s` (the run starts at 0)."""
    ns = ns_of(t_s)
    return Timestamp(sec=ns // NS_PER_S, nsec=ns % NS_PER_S)


def color(rgb: int, alpha: float = 1.0) -> Color:
    """A Foxglove colour from 0xRRGGBB and an opacity."""
    return Color(r=((rgb >> 16) & 255) / 255.0, g=((rgb >> 8) & 255) / 255.0,
                 b=(rgb & 255) / 255.0, a=alpha)


def pose(position: Sequence[float], rotation: Quaternion = _IDENTITY) -> Pose:
    """A pose from a position [m] and a rotation."""
    x, y, z = (float(v) for v in position)
    return Pose(position=Vector3(x=x, y=y, z=z), orientation=rotation)


def cube(box: Cuboid, rgb: int, alpha: float = 1.0) -> CubePrimitive:
    """A cube filling `box`."""
    sx, sy, sz = (max(float(s), 1e-4) for s in box.size)
    return CubePrimitive(pose=pose(box.center), size=Vector3(x=sx, y=sy, z=sz),
                         color=color(rgb, alpha))


def outline(box: Cuboid, rgb: int, thickness_px: float = 1.5) -> LinePrimitive:
    """The 12 edges of `box`, as a line list."""
    lo, hi = np.asarray(box.lo, dtype=float), np.asarray(box.hi, dtype=float)
    corners = [[(hi if (c >> a) & 1 else lo)[a] for a in range(3)] for c in range(8)]
    edges = [(a, b) for a in range(8) for b in range(a + 1, 8) if bin(a ^ b).count("1") == 1]
    points = [point(corners[i]) for e in edges for i in e]
    return LinePrimitive(type=LinePrimitiveLineType.LineList, pose=pose((0, 0, 0)),
                         thickness=thickness_px, scale_invariant=True, points=points,
                         color=color(rgb))


def point(xyz: Sequence[float]) -> Point3:
    """A Foxglove point [m]."""
    return Point3(x=float(xyz[0]), y=float(xyz[1]), z=float(xyz[2]))


def polyline(points_m: Iterable[Sequence[float]], rgb: int, *, pairs: bool = False,
             thickness_px: float = 2.0) -> LinePrimitive:
    """A line through `points_m` (a strip; `pairs`: separate segments)."""
    kind = LinePrimitiveLineType.LineList if pairs else LinePrimitiveLineType.LineStrip
    return LinePrimitive(type=kind, pose=pose((0, 0, 0)), thickness=thickness_px,
                         scale_invariant=True, points=[point(p) for p in points_m],
                         color=color(rgb))


def triangles(mesh: Mesh, rgb: int) -> TriangleListPrimitive:
    """A soil mesh as a triangle list (vertices indexed by its faces)."""
    return TriangleListPrimitive(pose=pose((0, 0, 0)), points=[point(v) for v in mesh.vertices],
                                 color=color(rgb), indices=[int(i) for i in mesh.faces.ravel()])


def label(text: str, at_m: Sequence[float], rgb: int) -> TextPrimitive:
    """A text that faces the camera, at `at_m`."""
    return TextPrimitive(pose=pose(at_m), billboard=True, font_size=14.0, scale_invariant=True,
                         color=color(rgb), text=text)


def entity(entity_id: str, t_s: float, *, frame: str = SITE_FRAME,
           cubes: list[CubePrimitive] | None = None, lines: list[LinePrimitive] | None = None,
           triangle_lists: list[TriangleListPrimitive] | None = None,
           texts: list[TextPrimitive] | None = None, frame_locked: bool = False) -> SceneEntity:
    """One entity that stays until replaced or deleted (lifetime 0: forever)."""
    return SceneEntity(timestamp=stamp(t_s), frame_id=frame, id=entity_id,
                       lifetime=Duration(sec=0, nsec=0), frame_locked=frame_locked,
                       cubes=cubes, lines=lines, triangles=triangle_lists, texts=texts)


def update(entities: Sequence[SceneEntity] = (), deleted: Sequence[str] = (),
           t_s: float = 0.0) -> SceneUpdate:
    """A scene update: these entities added or replaced, those ids deleted."""
    deletions = [SceneEntityDeletion(timestamp=stamp(t_s), id=i) for i in deleted]
    return SceneUpdate(deletions=deletions, entities=list(entities))
