"""Colours and materials of the scene, chosen far apart in hue so screenshots can be checked."""

from __future__ import annotations

import meshcat.geometry as g

from robot.tools.registry import COLOURS, label_of

SOIL = 0x9A5B34  # reddish brown
SITE_OUTLINE = 0x202020
GROUND = 0xB8B8A8  # the surface around the site
SOIL_XRAY_OPACITY = 0.45  # the page's x-ray toggle: see-through enough to show what is buried
GROUND_SIDE = 0x7A6A58  # the earth around and under the site (pit walls at its edge, floor)
TARGET = 0x10E040  # green: the pipe to uncover
OBSTRUCTION = 0xC020E0  # purple: anything else buried
TRUTH = 0xFFFFFF  # the ghost of the real objects
OPERATING = 0xFF6020  # the domain being worked
WORKING = 0x30B0E0  # completed working domains
TRAIL = 0x1050FF  # the tool tip's recent path, when its tool is not registered (an old log)
TOOL_TRAIL = {name: int(colour[1:], 16) for name, colour in COLOURS.items()}  # registry colours
CLOSEST = 0xFF0000  # the primary's closest approach to a true object
STRIKE = 0xFF2020  # a primary pass that struck a true object
DANGER = 0xFFD000  # the danger zone while someone is in it (yellow: a warning, not a strike)
PERSON = 0xFF8000  # a person in the danger zone (high-visibility orange)
# the legend: key (what the scene draws: `legend_paths`), words, colour
LEGEND = (("soil", "soil", SOIL), ("target", "target (believed)", TARGET),
          ("obstruction", "obstruction (believed)", OBSTRUCTION),
          ("operating", "operating domain", OPERATING), ("working", "working domain", WORKING),
          ("truth", "truth (wireframe)", TRUTH),
          *(("trail", f"tool trail: {label_of(name)}", c) for name, c in TOOL_TRAIL.items()),
          ("closest", "closest approach", CLOSEST), ("strike", "strike", STRIKE),
          ("danger", "danger zone", DANGER), ("person", "person", PERSON))
BACKGROUND_TOP = (0.92, 0.94, 0.98)
BACKGROUND_BOTTOM = (0.70, 0.74, 0.80)


# Draw order of the see-through layers (after the opaque soil, which writes depth, so the pit
# reads with its walls and floor; the page's x-ray toggle makes the soil see-through).
ORDER_SOIL, ORDER_BELIEF, ORDER_ENVELOPE, ORDER_DOMAIN, ORDER_TRUTH = 1, 2, 3, 4, 5


class OrderedMesh(g.Mesh):
    """A mesh with a three.js `renderOrder` (transparent objects are drawn in that order)."""

    def __init__(self, geometry: g.Geometry, material: g.Material, order: int) -> None:
        super().__init__(geometry, material)
        self.order = order

    def lower(self) -> dict[str, object]:
        """The object JSON with `renderOrder` added."""
        data: dict[str, object] = super().lower()
        data["object"]["renderOrder"] = self.order  # type: ignore[index]
        return data


def solid(color: int) -> g.Material:
    """An opaque, lit material."""
    return g.MeshLambertMaterial(color=color)


def soil() -> g.Material:
    """The soil: opaque and depth-writing, so cut faces, pit walls and floor hide the sky."""
    return g.MeshLambertMaterial(color=SOIL)


def believed(color: int) -> g.Material:
    """A believed object: opaque-looking, but drawn in the transparent pass, after the soil."""
    return g.MeshLambertMaterial(color=color, opacity=1.0, transparent=True)


def translucent(color: int, opacity: float) -> g.Material:
    """A see-through lit material (envelopes, domains)."""
    return g.MeshLambertMaterial(color=color, opacity=opacity, transparent=True, depthWrite=False)


def ghost() -> g.Material:
    """The truth: a white wireframe, so the belief shows through it."""
    return g.MeshBasicMaterial(color=TRUTH, wireframe=True, opacity=0.9, transparent=True)


def rgba_to_int(rgba: tuple[float, float, float, float] | list[float]) -> int:
    """0xRRGGBB from an RGBA tuple in [0, 1] (URDF material colours)."""
    r, gr, b = (max(0, min(255, round(255 * c))) for c in list(rgba)[:3])
    return (r << 16) | (gr << 8) | b
