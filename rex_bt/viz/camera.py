"""Camera presets framing the site (overview, top, side, follow tool) for `camera.js`.

Targets and offsets are in the Z-up site frame [m]; the overview looks at the site from the
side away from the truck, so the arm reaches toward the viewer and the truck stays behind.
"""

from __future__ import annotations

import math
from typing import Any

import meshcat
import meshcat.transformations as tf

from rex_bt.viz import palette
from rex_bt.world.geometry import Cuboid
from robot.model import TOOL_LINKS


def camera_presets(site: Cuboid, truck_xy_m: tuple[float, float] | None = None) -> dict[str, Any]:
    """The presets and the tool-tip paths `camera.js` follows."""
    cx, cy, _ = site.center
    size = max(site.size[0], site.size[1])
    top_z = site.hi[2]
    tx, ty = truck_xy_m if truck_xy_m is not None else (site.lo[0] - size, cy)
    away = (cx - tx, cy - ty)
    norm = math.hypot(*away) or 1.0
    ux, uy = away[0] / norm, away[1] / norm  # truck -> site
    sx, sy = uy, -ux  # to the right of that
    target = [cx, cy, top_z - 0.4 * site.size[2]]

    def offset(along: float, side: float, up: float) -> list[float]:
        return [round((along * ux + side * sx) * size, 4),
                round((along * uy + side * sy) * size, 4), round(up * size, 4)]

    presets = {
        # steep and far, zoomed (a telephoto): the site is central, the boom foreshortened
        # over it, and the near turret no longer looms over the small site
        "overview": {"target": [cx, cy, round(top_z - 0.3 * site.size[2], 4)],
                     "offset": offset(1.3, 0.8, 1.5), "zoom": 1.5},
        # a plan: straight down, site x to the right and y up the screen (a hair of y offset
        # keeps the orbit's up vector defined)
        "top": {"target": [cx, cy, top_z], "offset": [0.0, round(-0.001 * size, 4),
                                                         round(2.6 * size, 4)]},
        # level with the site's middle depth, from above the ground beside it, the earth
        # walls on that side hidden (`hide`): the soil's cut faces read as a section
        "side": {"target": [cx, cy, round(top_z - 0.5 * site.size[2], 4)],
                 "offset": offset(0.0, 2.4, 0.0), "lift": round(0.25 * size, 4),
                 "hide": ["/meshcat/site/ground/south", "/meshcat/site/ground/north",
                          "/meshcat/site/ground/east", "/meshcat/site/ground/west"]},
        "follow": {"target": target, "offset": offset(0.6, 0.4, 0.7)},
        # meshcat's own viewer (`--viz`, the console's 3-D view) cannot move its orbit target
        # from the world's origin: this telephoto, steep and far, frames the site from there
        "live": {"target": [round(cx + 0.12 * size * ux, 4), round(cy + 0.12 * size * uy, 4),
                            round(top_z - 0.8 * site.size[2], 4)],
                 "offset": offset(2.1, 1.18, 3.6), "zoom": 2.0},
    }
    tips = [f"/meshcat/robot/{links[-1]}" for shank, cutter in TOOL_LINKS.values()
            for links in [cutter or shank]]
    # no camera goes below this height [m]: the ground's surface plus a margin
    floor_z = round(top_z + 0.15 * size, 4)
    return {"presets": presets, "tools": tips, "xray": palette.SOIL_XRAY_OPACITY,
            "floor_z": floor_z}


def set_camera(vis: meshcat.Visualizer, preset: dict[str, Any]) -> None:
    """Put meshcat's camera at a preset (what `camera.js` does in the page)."""
    target, offset = preset["target"], preset["offset"]
    vis["/Cameras/default"].set_transform(tf.translation_matrix(target))
    # three.js is Y-up under "rotated": (x, y, z) in the site frame is (x, z, -y) there
    up = float(offset[2]) + float(preset.get("lift", 0.0))
    vis["/Cameras/default/rotated/<object>"].set_property(
        "position", [float(offset[0]), up, float(-offset[1])])
    vis["/Cameras/default/rotated/<object>"].set_property("zoom", float(preset.get("zoom", 1.0)))
