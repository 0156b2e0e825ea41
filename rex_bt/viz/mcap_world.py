"""The site's scene for Foxglove: one `SceneUpdate` topic per namespace, changing as the run does.

site (outline and the earth around it), truth (the true objects, once), belief (the world
model's objects and their uncertainty envelopes, from `world_model` events), domains (the
operating domain and the completed working domains), soil (columns of 12 x 12 cells, a column
re-sent when its exposed faces change, deleted when empty), trail (the tool tip's path of each
motion), closest (the primary's closest approach to a true object so far, and struck passes).
Drawn from what the viewer draws (`rex_bt.viz.scene`, `markers`), in Foxglove's primitives.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np
import numpy.typing as npt
from foxglove.messages import SceneEntity, SceneUpdate

from rex_bt.viz import palette
from rex_bt.viz.markers import nearest_points
from rex_bt.viz.mcap_scene import cube, entity, label, outline, polyline, triangles, update
from rex_bt.viz.scene import ENVELOPE_OPACITY, SoilView, ground_frame, safe_name, soil_chunks
from rex_bt.viz.soil_mesh import exposed_faces, faces_mesh
from rex_bt.world.geometry import Cuboid

Publish = Callable[[str, SceneUpdate, float], None]  # (namespace, update, simulated s)
TOOL_RGB = {"scanner": 0x3070D0, "primary": 0xD04020, "secondary": 0x20A060}
DOMAIN_ALPHA = 0.15


class WorldScene:
    """Keeps what is drawn of the site and publishes each change through `publish`."""

    def __init__(self, publish: Publish) -> None:
        self.publish = publish
        self.truth: dict[str, Cuboid] = {}
        self.closest_m = math.inf
        self._faces: list[npt.NDArray[np.bool_]] | None = None
        self._columns: set[str] = set()
        self._working: set[str] = set()
        self._motions = 0
        self._strikes = 0

    def draw_site(self, site: Cuboid, t_s: float) -> None:
        """The site's outline and the earth around it."""
        ground = [entity(f"ground/{name}", t_s, cubes=[
                      cube(box, palette.GROUND_SIDE if name == "floor" else palette.GROUND)])
                  for name, box in ground_frame(site).items()]
        edges = entity("outline", t_s, lines=[outline(site, palette.SITE_OUTLINE)])
        self.publish("site", update([edges, *ground]), t_s)

    def draw_truth(self, objects: dict[str, Cuboid], t_s: float) -> None:
        """The true objects: a see-through box and its edges each."""
        self.truth = dict(objects)
        self.publish("truth", update([
            entity(f"object/{safe_name(name)}", t_s, cubes=[cube(box, palette.TRUTH, 0.25)],
                   lines=[outline(box, palette.TRUTH)])
            for name, box in sorted(objects.items())]), t_s)

    def believe(self, name: str, is_target: bool, bounds: Cuboid, uncertainty_m: float,
                t_s: float) -> None:
        """An object as the world model now holds it, and its uncertainty envelope."""
        rgb = palette.TARGET if is_target else palette.OBSTRUCTION
        key = safe_name(name)
        self.publish("belief", update([
            entity(f"object/{key}", t_s, cubes=[cube(bounds, rgb, 0.9)]),
            entity(f"envelope/{key}", t_s,
                   cubes=[cube(bounds.inflated(uncertainty_m), rgb, ENVELOPE_OPACITY)])]), t_s)

    def operating(self, region: Cuboid | None, t_s: float) -> None:
        """The operating domain, or none."""
        if region is None:
            self.publish("domains", update(deleted=["operating"], t_s=t_s), t_s)
            return
        shown = entity("operating", t_s, cubes=[cube(region, palette.OPERATING, DOMAIN_ALPHA)])
        self.publish("domains", update([shown]), t_s)

    def working(self, name: str, region: Cuboid, t_s: float) -> None:
        """A completed working domain (a repeated name gets `_2`, `_3`, ...)."""
        key, n = safe_name(name), 1
        while (f"{key}_{n}" if n > 1 else key) in self._working:
            n += 1
        key = f"{key}_{n}" if n > 1 else key
        self._working.add(key)
        done = entity(f"working/{key}", t_s, cubes=[cube(region, palette.WORKING, DOMAIN_ALPHA)])
        self.publish("domains", update([done]), t_s)

    def soil(self, grid: SoilView, t_s: float) -> int:
        """Re-send the soil columns whose exposed faces changed; how many were sent."""
        removed, objects = grid.removed_by != 0, grid.object_id != 0
        solid = ~removed & ~objects
        faces = exposed_faces(solid, solid | objects)
        shown: list[SceneEntity] = []
        gone: list[str] = []
        for name, region in soil_chunks(grid.shape):
            if self._faces is not None and all(np.array_equal(new[region], old[region])
                                               for new, old in zip(faces, self._faces,
                                                                   strict=True)):
                continue
            mesh = faces_mesh(faces, grid.origin_m, grid.resolution_m, region)
            column = f"column/{name}"
            if mesh.is_empty:
                if column in self._columns:
                    gone.append(column)
                    self._columns.discard(column)
                continue
            shown.append(entity(column, t_s, triangle_lists=[triangles(mesh, palette.SOIL)]))
            self._columns.add(column)
        self._faces = faces
        if shown or gone:
            self.publish("soil", update(shown, gone, t_s), t_s)
        return len(shown) + len(gone)

    def trail(self, tool: str, tips_m: Sequence[Sequence[float]], t_s: float) -> None:
        """One motion's tool-tip path, kept (one entity per motion, in the tool's colour)."""
        if len(tips_m) < 2:
            return
        self._motions += 1
        line = polyline(tips_m, TOOL_RGB.get(tool, palette.TRAIL))
        self.publish("trail", update([entity(f"motion/{self._motions:04d}", t_s, lines=[line])]),
                     t_s)

    def primary_pass(self, swept: Cuboid, t_s: float) -> tuple[float, str] | None:
        """A primary pass's clearance to the nearest true object [m], and that object's name.

        Redraws the closest approach when the pass came closer than any before.
        """
        if not self.truth:
            return None
        name, box = min(self.truth.items(), key=lambda kv: swept.distance_to(kv[1]))
        distance = swept.distance_to(box)
        if distance < self.closest_m:
            self.closest_m = distance
            a, b = nearest_points(swept, box)
            mid = [(p + q) / 2.0 for p, q in zip(a, b, strict=True)]
            text = label(f"closest {100.0 * distance:.1f} cm to {name}", mid, palette.CLOSEST)
            shown = entity("closest", t_s, lines=[polyline([a, b], palette.CLOSEST, pairs=True,
                                                          thickness_px=3.0)], texts=[text])
            self.publish("closest", update([shown]), t_s)
        return distance, name

    def strike(self, swept: Cuboid, t_s: float) -> None:
        """A pass that struck a true object: its swept box stays, in red."""
        self._strikes += 1
        struck = entity(f"strike/{self._strikes}", t_s, cubes=[cube(swept, palette.STRIKE, 0.55)])
        self.publish("closest", update([struck]), t_s)
