"""The danger zone and a person in it, drawn while a perimeter fault (`person`) holds the run.

Hidden otherwise: the zone is the world's (`Scenario.danger_zone`), the person a plain figure
(body and head) standing in the zone beside the site, on the side away from the truck.
"""

from __future__ import annotations

import meshcat.geometry as g
import numpy as np

from rex_bt.viz import palette
from rex_bt.viz.scene import Sink, box_matrix, outline
from rex_bt.world.geometry import Cuboid

ZONE_PATH, PERSON_PATH = "danger/zone", "danger/person"
PERSON_HEIGHT_M = 1.75


class DangerView:
    """Defines the zone and the person once (hidden); `show` toggles both at a time."""

    def __init__(self, sink: Sink, zone: Cuboid, site: Cuboid,
                 truck_xy_m: tuple[float, float] | None) -> None:
        self.sink = sink
        self.zone = zone
        self.shown = False
        self.head_m: list[float] = []
        floor = Cuboid(zone.lo, (zone.hi[0], zone.hi[1], zone.lo[2] + 0.02))
        sink.define(f"{ZONE_PATH}/floor", palette.OrderedMesh(
            g.Box([1.0, 1.0, 1.0]), palette.translucent(palette.DANGER, 0.25),
            palette.ORDER_DOMAIN), None, 0.0)
        sink.pose(f"{ZONE_PATH}/floor", box_matrix(floor), 0.0)
        sink.define(f"{ZONE_PATH}/edge", outline(zone, palette.DANGER), None, 0.0)
        x, y = self._spot(zone, site, truck_xy_m)
        body = Cuboid((x - 0.2, y - 0.15, zone.lo[2]), (x + 0.2, y + 0.15,
                                                        zone.lo[2] + PERSON_HEIGHT_M - 0.3))
        sink.define(f"{PERSON_PATH}/body", g.Box([1.0, 1.0, 1.0]),
                    palette.solid(palette.PERSON), 0.0)
        sink.pose(f"{PERSON_PATH}/body", box_matrix(body), 0.0)
        sink.define(f"{PERSON_PATH}/head", g.Sphere(0.14), palette.solid(palette.PERSON), 0.0)
        head = np.eye(4)
        head[:3, 3] = (x, y, zone.lo[2] + PERSON_HEIGHT_M - 0.14)
        self.head_m = [round(x, 4), round(y, 4), round(zone.lo[2] + PERSON_HEIGHT_M, 4)]
        sink.pose(f"{PERSON_PATH}/head", head, 0.0)
        for path in (ZONE_PATH, PERSON_PATH):
            sink.visible(path, False, 0.0)

    @staticmethod
    def _spot(zone: Cuboid, site: Cuboid, truck: tuple[float, float] | None) -> tuple[float, float]:
        """Midway between the site's edge and the zone's, away from the truck."""
        cx, cy, _ = site.center
        tx = truck[0] if truck is not None else site.lo[0] - 1.0
        if tx < cx:
            return (site.hi[0] + zone.hi[0]) / 2, cy
        return (site.lo[0] + zone.lo[0]) / 2, cy

    def show(self, on: bool, t_s: float) -> None:
        """The zone and the person from `t_s` on (or not)."""
        if on == self.shown:
            return
        self.shown = on
        for path in (ZONE_PATH, PERSON_PATH):
            self.sink.visible(path, on, t_s)


def legend_paths(nodes: dict[str, str], target: str | None) -> dict[str, list[str]]:
    """{legend key: meshcat paths that draw it}, from the scene's bookkeeping (`Scene.nodes`)."""
    out: dict[str, list[str]] = {"soil": ["/meshcat/site/soil"],
                                 "trail": ["/meshcat/markers/trail"],
                                 "closest": ["/meshcat/markers/closest"],
                                 "strike": ["/meshcat/markers/strikes"],
                                 "danger": [f"/meshcat/{ZONE_PATH}"],
                                 "person": [f"/meshcat/{PERSON_PATH}"]}
    kinds = {"operating": "operating", "working": "working", "truth": "truth"}
    for path, kind in nodes.items():
        if kind == "belief":
            key = "target" if target and path.endswith("/" + target) else "obstruction"
            out.setdefault(key, []).append(f"/meshcat/{path}")
        elif kind in kinds:
            out.setdefault(kinds[kind], []).append(f"/meshcat/{path}")
    return out
