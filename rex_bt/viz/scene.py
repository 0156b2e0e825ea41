"""The scene graph of a run, named by meaning, drawn through a `Sink` (live server or recording).

Paths: `site/outline`, `site/soil/<chunk>`, `world_model/objects/<name>`,
`world_model/envelopes/<name>`, `truth/objects/<name>`, `domains/operating`,
`domains/working/<name>`, `robot/<link>`. Boxes are unit cubes scaled by their pose, so a changed
belief is a new pose, not a new object. `nodes` is the scene's own bookkeeping of what exists.
"""

from __future__ import annotations

import re
from typing import Protocol

import meshcat
import meshcat.geometry as g
import numpy as np
import numpy.typing as npt

from rex_bt.oracle import SoilView
from rex_bt.viz import palette
from rex_bt.viz.camera import camera_presets, set_camera
from rex_bt.viz.robot_view import RobotView
from rex_bt.viz.soil_mesh import Mesh, Region, exposed_faces, faces_mesh
from rex_bt.world.geometry import Cuboid

Matrix = npt.NDArray[np.float64]
CHUNK_CELLS = 12  # soil is meshed in columns of 12 x 12 cells, so a cut re-sends only its columns
ENVELOPE_OPACITY = 0.22
DOMAIN_OPACITY = 0.12
_MIN_SIZE_M = 1e-4


class Sink(Protocol):
    """Where drawing goes: immediately to a server, or into a timeline for a recording."""

    vis: meshcat.Visualizer

    def define(self, path: str, geometry: g.Geometry | g.Object,
               material: g.Material | None, t_s: float) -> None:
        """Create the object at `path`, visible from `t_s`."""

    def replace(self, path: str, geometry: g.Geometry | g.Object | None,
                material: g.Material | None, t_s: float) -> None:
        """Swap the object at `path` from `t_s` on (None: nothing there any more)."""

    def pose(self, path: str, matrix: Matrix, t_s: float, *, hold: bool = True) -> None:
        """Place `path` (a 4x4 that may scale) from `t_s`; `hold`: jump, do not glide there."""

    def visible(self, path: str, on: bool, t_s: float) -> None:
        """Show or hide `path` from `t_s`."""


def safe_name(name: str) -> str:
    """A meshcat path element from a domain or object name ("origin corner" -> "origin_corner")."""
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", name.strip()) or "unnamed"


def box_matrix(box: Cuboid) -> Matrix:
    """Pose of a unit cube that fills `box` [m]."""
    m = np.diag([max(s, _MIN_SIZE_M) for s in box.size] + [1.0])
    m[:3, 3] = box.center
    return m


def cuboid_of(bounds: dict[str, float]) -> Cuboid:
    """A Cuboid from an event's `min_x` ... `max_z` dict [m]."""
    return Cuboid.from_bounds(bounds["min_x"], bounds["max_x"], bounds["min_y"], bounds["max_y"],
                              bounds["min_z"], bounds["max_z"])


def outline(box: Cuboid, color: int) -> g.LineSegments:
    """The 12 edges of `box` as line segments."""
    lo, hi = np.asarray(box.lo), np.asarray(box.hi)
    corners = np.array([[(hi if (c >> a) & 1 else lo)[a] for a in range(3)] for c in range(8)])
    edges = [(a, b) for a in range(8) for b in range(a + 1, 8) if bin(a ^ b).count("1") == 1]
    points = np.array([corners[i] for e in edges for i in e], dtype=np.float32)
    return g.LineSegments(g.PointsGeometry(points.T), g.LineBasicMaterial(color=color))


class Scene:
    """Draws the run through a sink and remembers which paths it made (`nodes`: path -> kind)."""

    def __init__(self, sink: Sink) -> None:
        self.sink = sink
        self.nodes: dict[str, str] = {}
        self.robot: RobotView | None = None
        self.target_name: str | None = None
        self._faces: list[npt.NDArray[np.bool_]] | None = None
        self._working: set[str] = set()
        self._believed: dict[str, Cuboid] = {}

    # --- static parts ---------------------------------------------------------------------
    def draw_site(self, site: Cuboid) -> None:
        """The site's outline, the camera on the site, a light background."""
        self.sink.define("site/outline", outline(site, palette.SITE_OUTLINE), None, 0.0)
        self.nodes["site/outline"] = "outline"
        for name, box in ground_frame(site).items():
            path = f"site/ground/{name}"
            colour = palette.GROUND_SIDE if name == "floor" else palette.GROUND
            self.sink.define(path, g.Box([1.0, 1.0, 1.0]), palette.solid(colour), 0.0)
            self.sink.pose(path, box_matrix(box), 0.0)
            self.nodes[path] = "ground"
        place_camera(self.sink.vis, site)

    def draw_truth(self, objects: dict[str, Cuboid]) -> None:
        """The true objects as a wireframe ghost (switch `truth` off in meshcat's controls)."""
        for name, box in sorted(objects.items()):
            path = f"truth/objects/{safe_name(name)}"
            self.sink.define(path, _box(palette.ghost(), palette.ORDER_TRUTH), None, 0.0)
            self.sink.pose(path, box_matrix(box), 0.0)
            self.nodes[path] = "truth"

    def draw_robot(self, robot: RobotView, q: npt.ArrayLike, tool: str | None) -> None:
        """The truck and arm at `q`, with only `tool` showing of the three tools."""
        self.robot = robot
        for node in robot.nodes:
            self.sink.define(node.path, node.geometry, palette.solid(node.color), 0.0)
            self.nodes[node.path] = "robot"
        self.robot_pose(q, 0.0, hold=True)
        self.mount(tool, 0.0)

    # --- changing parts -------------------------------------------------------------------
    def soil(self, grid: SoilView, t_s: float) -> int:
        """Re-mesh the soil columns whose exposed faces changed; the number of columns re-sent."""
        removed = grid.removed_by != 0
        objects = grid.object_id != 0
        solid = ~removed & ~objects
        faces = exposed_faces(solid, solid | objects)
        sent = 0
        for name, region in soil_chunks(grid.shape):
            if self._faces is not None and all(
                np.array_equal(new[region], old[region])
                for new, old in zip(faces, self._faces, strict=True)
            ):
                continue
            mesh = faces_mesh(faces, grid.origin_m, grid.resolution_m, region)
            path = f"site/soil/{name}"
            self.sink.replace(path, soil_geometry(mesh), None, t_s)
            self.nodes[path] = "soil"
            sent += 1
        self._faces = faces
        return sent

    def believe(self, name: str, role: str, bounds: Cuboid, uncertainty_m: float,
                t_s: float) -> None:
        """An object as the world model holds it, and its uncertainty envelope."""
        is_target = role == "target" or name == self.target_name
        colour = palette.TARGET if is_target else palette.OBSTRUCTION
        key = safe_name(name)
        body, envelope = f"world_model/objects/{key}", f"world_model/envelopes/{key}"
        if body not in self.nodes:
            self.sink.define(body, _box(palette.believed(colour), palette.ORDER_BELIEF), None, t_s)
            self.sink.define(envelope, _box(palette.translucent(colour, ENVELOPE_OPACITY),
                                            palette.ORDER_ENVELOPE), None, t_s)
            self.nodes[body], self.nodes[envelope] = "belief", "envelope"
        self.sink.pose(body, box_matrix(bounds), t_s)
        self.sink.pose(envelope, box_matrix(bounds.inflated(uncertainty_m)), t_s)
        self._believed[name] = bounds

    def operating(self, region: Cuboid | None, t_s: float) -> None:
        """The current operating domain, or none."""
        path = "domains/operating"
        if region is None:
            if path in self.nodes:
                self.sink.visible(path, False, t_s)
            return
        if path not in self.nodes:
            self.sink.define(path, _box(palette.translucent(palette.OPERATING, DOMAIN_OPACITY),
                                        palette.ORDER_DOMAIN), None, t_s)
            self.nodes[path] = "operating"
        self.sink.pose(path, box_matrix(region), t_s)
        self.sink.visible(path, True, t_s)

    def working(self, name: str, region: Cuboid, t_s: float) -> None:
        """A completed working domain (names repeat: the second 'middle region' gets '_2')."""
        key, n = safe_name(name), 1
        while f"{key}{'' if n == 1 else f'_{n}'}" in self._working:
            n += 1
        key = f"{key}{'' if n == 1 else f'_{n}'}"
        self._working.add(key)
        path = f"domains/working/{key}"
        self.sink.define(path, _box(palette.translucent(palette.WORKING, DOMAIN_OPACITY),
                                    palette.ORDER_DOMAIN), None, t_s)
        self.sink.pose(path, box_matrix(region), t_s)
        self.nodes[path] = "working"

    def robot_pose(self, q: npt.ArrayLike, t_s: float, *, hold: bool = False) -> None:
        """Place every arm node for configuration `q`."""
        if self.robot is None:
            return
        for path, matrix in self.robot.poses(q).items():
            self.sink.pose(path, matrix, t_s, hold=hold)

    def mount(self, tool: str | None, t_s: float) -> None:
        """Show the mounted tool only."""
        if self.robot is None:
            return
        for path, on in self.robot.tool_visibility(tool).items():
            self.sink.visible(path, on, t_s)


def ground_frame(site: Cuboid, margin_m: float = 3.0,
                 below_m: float = 0.1) -> dict[str, Cuboid]:
    """Earth around the site, level with its surface and as deep, and a floor under it.

    Solid, so a cut at the site's edge shows a wall of earth and a cut to the site's bottom a
    floor, never the sky.
    """
    (x0, y0, zb), (x1, y1, z1) = site.lo, site.hi
    z0 = zb - below_m
    ox0, oy0, ox1, oy1 = x0 - margin_m, y0 - margin_m, x1 + margin_m, y1 + margin_m
    return {
        "south": Cuboid((ox0, oy0, z0), (ox1, y0, z1)),
        "north": Cuboid((ox0, y1, z0), (ox1, oy1, z1)),
        "west": Cuboid((ox0, y0, z0), (x0, y1, z1)),
        "east": Cuboid((x1, y0, z0), (ox1, y1, z1)),
        "floor": Cuboid((x0, y0, z0), (x1, y1, zb)),
    }


def soil_chunks(shape: tuple[int, ...]) -> list[tuple[str, Region]]:
    """Columns of CHUNK_CELLS x CHUNK_CELLS cells, full depth, named `c<i>_<j>`."""
    out: list[tuple[str, Region]] = []
    for i in range(0, shape[0], CHUNK_CELLS):
        for j in range(0, shape[1], CHUNK_CELLS):
            region = (slice(i, i + CHUNK_CELLS), slice(j, j + CHUNK_CELLS), slice(0, shape[2]))
            out.append((f"c{i // CHUNK_CELLS}_{j // CHUNK_CELLS}", region))
    return out


def soil_geometry(mesh: Mesh) -> g.Mesh | None:
    """Meshcat object of a soil mesh; None when the column is empty."""
    if mesh.is_empty:
        return None
    return palette.OrderedMesh(g.TriangularMeshGeometry(mesh.vertices, mesh.faces),
                               palette.soil(), palette.ORDER_SOIL)


def _box(material: g.Material, order: int) -> g.Mesh:
    return palette.OrderedMesh(g.Box([1.0, 1.0, 1.0]), material, order)


def place_camera(vis: meshcat.Visualizer, site: Cuboid) -> None:
    """The overview camera on the site (the listener re-aims it once it knows the truck)."""
    set_camera(vis, camera_presets(site)["presets"]["live"])
    vis["/Background"].set_property("top_color", list(palette.BACKGROUND_TOP))
    vis["/Background"].set_property("bottom_color", list(palette.BACKGROUND_BOTTOM))
    vis["/Grid"].set_property("visible", False)
