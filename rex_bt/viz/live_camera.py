"""Camera presets and the soil x-ray for a live meshcat viewer (the console's 3-D view).

meshcat's own page orbits about the world's origin and takes no orbit target, so a preset moves
the scene instead: `/meshcat` is shifted by minus the preset's target, and the camera sits at the
preset's offset from the origin, which is then where it looks (the recording moves the target).
"""

from __future__ import annotations

from typing import Any

import meshcat
import meshcat.transformations as tf

from rex_bt.viz import palette

PRESETS = ("overview", "top", "side")


def live_preset(vis: meshcat.Visualizer, presets: dict[str, Any], name: str,
                floor_z: float | None = None) -> None:
    """Look at preset `name` (one of PRESETS) in a live viewer."""
    preset = presets[name]
    target, offset = preset["target"], preset["offset"]
    up = float(offset[2]) + float(preset.get("lift", 0.0))
    if floor_z is not None:
        up = max(up, floor_z - float(target[2]))  # never under the ground
    vis["/meshcat"].set_transform(tf.translation_matrix([-float(v) for v in target]))
    vis["/Cameras/default"].set_transform(tf.identity_matrix())
    # three.js is Y-up under "rotated": (x, y, z) in the site frame is (x, z, -y) there
    camera = vis["/Cameras/default/rotated/<object>"]
    camera.set_property("position", [float(offset[0]), up, float(-offset[1])])
    camera.set_property("zoom", float(preset.get("zoom", 1.0)))
    for path in preset.get("hide", []):
        vis[path].set_property("visible", False)
    for other in PRESETS:
        if other != name:
            for path in presets[other].get("hide", []):
                if path not in preset.get("hide", []):
                    vis[path].set_property("visible", True)


def live_xray(vis: meshcat.Visualizer, on: bool) -> None:
    """The soil see-through (its colour's alpha, which meshcat applies to every column) or not."""
    r, g, b = ((palette.SOIL >> s & 0xFF) / 255.0 for s in (16, 8, 0))
    vis["/meshcat/site/soil"].set_property(
        "color", [r, g, b, palette.SOIL_XRAY_OPACITY if on else 1.0])
