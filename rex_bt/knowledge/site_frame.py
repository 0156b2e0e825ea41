"""The target-aligned view of the site that the planning rules reason in.

`along` is the horizontal axis the target runs in, `across` the other; the excavation works on one
side of the target (the origin's side when there is room for the tool, else the far side).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import cast

from rex_bt.interface import Heading
from rex_bt.world.geometry import Cuboid

AXIS_NAMES = ("x", "y", "z")


@dataclass(frozen=True)
class TargetFrame:
    """Axes and the working side, from the target's believed envelope."""

    along: int  # 0 (x) or 1 (y)
    across: int
    side: int  # -1: the side towards across = 0 (the origin's); +1: the far side
    site: Cuboid
    target: Cuboid  # the target's envelope [m]

    @staticmethod
    def of(site: Cuboid, target: Cuboid, clearance_m: float, min_width_m: float) -> TargetFrame:
        """Choose the axes from the target's long side, and the side with room for the tool."""
        along = 0 if target.size[0] >= target.size[1] else 1
        across = 1 - along
        near_width = target.lo[across] - clearance_m - site.lo[across]
        side = -1 if near_width >= min_width_m else +1
        return TargetFrame(along, across, side, site, target)

    @property
    def along_name(self) -> str:
        """'x' or 'y'."""
        return AXIS_NAMES[self.along]

    @property
    def toward_target_heading(self) -> Heading:
        """The heading that advances a face from the working side toward the target."""
        sign = "+" if self.side < 0 else "-"
        return cast(Heading, f"{sign}{AXIS_NAMES[self.across]}")

    def band(self, clearance_m: float, wall_margin_m: float = 0.0) -> tuple[float, float]:
        """The across-range of the working side, clear of the target and of the site wall.

        It keeps `clearance_m` from the target and `wall_margin_m` from the wall parallel to it.
        """
        if self.side < 0:
            return (self.site.lo[self.across] + wall_margin_m,
                    self.target.lo[self.across] - clearance_m)
        return (self.target.hi[self.across] + clearance_m,
                self.site.hi[self.across] - wall_margin_m)

    def beyond(self, beyond_m: float) -> float:
        """The across-coordinate just past the target's far face."""
        if self.side < 0:
            return min(self.target.hi[self.across] + beyond_m, self.site.hi[self.across])
        return max(self.target.lo[self.across] - beyond_m, self.site.lo[self.across])

    def box(
        self, along: tuple[float, float], across: tuple[float, float], z: tuple[float, float]
    ) -> Cuboid:
        """A cuboid from ranges in this frame."""
        lo = [0.0, 0.0, min(z)]
        hi = [0.0, 0.0, max(z)]
        lo[self.along], hi[self.along] = min(along), max(along)
        lo[self.across], hi[self.across] = min(across), max(across)
        return Cuboid((lo[0], lo[1], lo[2]), (hi[0], hi[1], hi[2]))

    def along_range(self, box: Cuboid) -> tuple[float, float]:
        """`box`'s extent along the target."""
        return box.lo[self.along], box.hi[self.along]

    def across_range(self, box: Cuboid) -> tuple[float, float]:
        """`box`'s extent across the target."""
        return box.lo[self.across], box.hi[self.across]


def uncovered_spans(
    spans: list[tuple[float, float]], want: tuple[float, float], min_m: float = 1e-3
) -> list[tuple[float, float]]:
    """The parts of `want` that no span covers, longer than `min_m`, in order."""
    out: list[tuple[float, float]] = []
    end = want[0]
    for a, b in sorted(spans):
        if a > end + min_m and end < want[1]:
            out.append((end, min(a, want[1])))
        end = max(end, b)
    if want[1] - end > min_m:
        out.append((end, want[1]))
    return out


def lance_wide(piece: Cuboid, frame: TargetFrame, trench: tuple[float, float], min_m: float
               ) -> Cuboid:
    """A sliver beside the auger's block, widened into the dug block so the lance fits it."""
    lo, hi = frame.across_range(piece)
    if hi - lo >= min_m:
        return piece
    if abs(lo - trench[0]) < 1e-6:  # on the trench's near wall: grow toward its middle
        hi = min(lo + min_m, trench[1])
    else:
        lo = max(hi - min_m, trench[0])
    return frame.box(frame.along_range(piece), (lo, hi), (piece.lo[2], piece.hi[2]))


def merge_along(pieces: list[Cuboid], frame: TargetFrame) -> list[Cuboid]:
    """Join pieces that meet end to end along the trench with the same section."""
    out: list[Cuboid] = []
    for p in pieces:
        last = out[-1] if out else None
        if (last is not None and abs(frame.along_range(last)[1] - frame.along_range(p)[0]) < 1e-6
                and frame.across_range(last) == frame.across_range(p)
                and (last.lo[2], last.hi[2]) == (p.lo[2], p.hi[2])):
            a = (frame.along_range(last)[0], frame.along_range(p)[1])
            out[-1] = frame.box(a, frame.across_range(p), (p.lo[2], p.hi[2]))
        else:
            out.append(p)
    return out

