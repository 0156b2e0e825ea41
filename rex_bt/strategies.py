"""Element, sequence and volume control (paper 2.4.1): how an operating domain becomes commands.

All three cover the same volume; they differ in how much the supervisor cuts it up itself, so in
its clips, its messages and its extensions. Every command is checked against the known objects'
tolerance zones here: nothing destructive is ever sent into one.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar

from rex_bt.interface import HEADING_AXIS, Heading
from rex_bt.record.tally import Tally
from rex_bt.world.geometry import Cuboid, ends_on_site_faces, extend_out_of_site, principal_axis
from robot.box_slabs import slabs_around

if TYPE_CHECKING:  # only annotations: `rex --help` reads STRATEGIES without numpy
    from rex_bt.world_model.model import WorldModel

EXTENSION_M = 1.0  # how far a continuous pipeline is carried past the site face [m]


@dataclass(frozen=True)
class Piece:
    """One command's volume, in the order the tool should work it."""

    volume: Cuboid
    heading: Heading


class Strategy(ABC):
    """Cuts an operating domain into the volumes the supervisor commands one by one."""

    name: str = ""
    run_wide_extensions = False  # volume control extends each object once per run

    def __init__(self) -> None:
        self._extended: dict[tuple[str, str], Cuboid] = {}

    def commands(
        self,
        domain: Cuboid,
        heading: Heading,
        element_m: tuple[float, float, float],
        model: WorldModel,
        zones: dict[str, float],
        tally: Tally,
        scope: str,
    ) -> list[Piece]:
        """The pieces to command, each clipped to the site and kept out of every tolerance zone.

        Args:
            domain: the operating domain to cover, in the site frame [m].
            heading: the tool's heading; pieces are ordered along it (layers across it).
            element_m: the tool's gross element (x, y, depth) [m], the size of one piece for
                element control (sequence control keeps only its width and depth).
            model: the world model: the site to clip to and the known objects.
            zones: a known object's name -> the zone width [m] this tool must keep from it;
                objects not in `zones` may be touched (the air knife).
            tally: counts every clip and every pipeline extension (the paper's Figure 3-1).
            scope: the decision's region; a zone's extension past the site is computed once per
                scope (once per run under volume control).

        Returns:
            The pieces in working order, none degenerate (thinner than 1 mm) and none inside a
            zone; empty when the whole domain lies outside the site or in zones.
        """
        pieces: list[Piece] = []
        for volume in self.split(domain, heading, element_m):
            inside = tally.clip(volume, model.site)
            if inside is None:
                continue
            parts = [inside]
            for name, width in sorted(zones.items()):
                zone = self._object_zone(model, name, width, tally, scope)
                parts = [q for p in parts for q in _subtract(p, zone, tally)]
            pieces.extend(Piece(p, heading) for p in parts if not p.is_degenerate(1e-3))
        return pieces

    def _object_zone(
        self, model: WorldModel, name: str, width_m: float, tally: Tally, scope: str
    ) -> Cuboid:
        """The object's tolerance zone, a continuous pipeline carried on past the site faces."""
        obj = model.objects[name]
        key = (name if self.run_wide_extensions else f"{scope}/{name}", repr(obj.bounds))
        ext = self._extended.get(key)
        if ext is None:
            axis = principal_axis(obj.bounds)
            ext = obj.envelope
            if axis != 2 and ends_on_site_faces(obj.envelope, model.site, axis):
                ext = extend_out_of_site(obj.envelope, model.site, EXTENSION_M, axis)
                tally.extensions += 1
            self._extended[key] = ext
        return ext.inflated(width_m)

    @abstractmethod
    def split(
        self, domain: Cuboid, heading: Heading, element_m: tuple[float, float, float]
    ) -> list[Cuboid]:
        """The domain cut into this strategy's command volumes, in working order."""


class VolumeControl(Strategy):
    """The whole domain in one command: the tool plans locally."""

    name = "volume"
    run_wide_extensions = True

    def split(
        self, domain: Cuboid, heading: Heading, element_m: tuple[float, float, float]
    ) -> list[Cuboid]:
        """One piece: the domain."""
        return [domain]


class GridControl(Strategy):
    """The supervisor cuts the domain into a grid of pieces itself (`_grid`)."""

    strips: ClassVar[bool] = False  # a row is one piece (sequence) or a row of elements

    def split(
        self, domain: Cuboid, heading: Heading, element_m: tuple[float, float, float]
    ) -> list[Cuboid]:
        """Layer by layer along the heading, boustrophedon: elements, or rows as strips."""
        return _grid(domain, heading, element_m, strips=self.strips)


class ElementControl(GridControl):
    """The supervisor cuts the domain into tool-reach elements and commands each (paper 2.4.1)."""

    name = "element"


class SequenceControl(GridControl):
    """Strips: the element with one constraint removed (its length along the domain)."""

    name = "sequence"
    strips = True


STRATEGIES: dict[str, type[Strategy]] = {
    "element": ElementControl,
    "sequence": SequenceControl,
    "volume": VolumeControl,
}


def make_strategy(name: str) -> Strategy:
    """A fresh strategy by name."""
    return STRATEGIES[name]()


def _cuts(lo: float, hi: float, step: float) -> list[tuple[float, float]]:
    """[lo, hi] in equal steps at least `step` long (one when shorter).

    No element is narrower than the tool, so the tool never overhangs the domain's outer faces.
    """
    n = max(1, math.floor((hi - lo) / step + 1e-9))
    width = (hi - lo) / n
    return [(lo + k * width, lo + (k + 1) * width) for k in range(n)]


def _grid(
    domain: Cuboid, heading: Heading, element_m: tuple[float, float, float], strips: bool
) -> list[Cuboid]:
    """Layers across the heading (top-down for `down`), each rastered in rows of elements."""
    depth_axis = HEADING_AXIS[heading]
    face_axes = [a for a in (0, 1, 2) if a != depth_axis]
    if 2 in face_axes:
        # advancing a face: work each slice top-down, so a plunged tool only meets cleared soil
        col_axis, row_axis = 2, face_axes[0]
    else:
        # digging down: rows run along the face's longer side; with `strips` a row is one piece
        row_axis, col_axis = sorted(face_axes, key=lambda a: -domain.size[a])
    reach = {depth_axis: element_m[2], row_axis: element_m[0], col_axis: element_m[1]}
    layers = _cuts(domain.lo[depth_axis], domain.hi[depth_axis], reach[depth_axis])
    if heading in ("down", "-x", "-y"):
        layers.reverse()  # work from the face the tool meets first
    cols = _cuts(domain.lo[col_axis], domain.hi[col_axis], reach[col_axis])
    if col_axis == 2:
        cols.reverse()
    rows = [(domain.lo[row_axis], domain.hi[row_axis])] if strips else _cuts(
        domain.lo[row_axis], domain.hi[row_axis], reach[row_axis])
    out: list[Cuboid] = []
    for li, layer in enumerate(layers):
        for ci, col in enumerate(cols):
            ordered = rows if (li + ci) % 2 == 0 else list(reversed(rows))
            for row in ordered:
                lo, hi = [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]
                for axis, (a, b) in ((depth_axis, layer), (col_axis, col), (row_axis, row)):
                    lo[axis], hi[axis] = a, b
                out.append(Cuboid((lo[0], lo[1], lo[2]), (hi[0], hi[1], hi[2])))
    return out


def _subtract(box: Cuboid, cut: Cuboid, tally: Tally) -> list[Cuboid]:
    """`box` minus `cut`, as up to six disjoint cuboids (one clip)."""
    common = tally.clip(box, cut)
    if common is None:
        return [box]
    return [Cuboid(lo, hi) for lo, hi in slabs_around(box.lo, box.hi, common.lo, common.hi)]
