"""Box minus box as disjoint slabs: the one subtraction the supervisor and the machine share."""

from __future__ import annotations

from collections.abc import Sequence

Vec3 = tuple[float, float, float]


def slabs_around(lo: Sequence[float], hi: Sequence[float], cut_lo: Sequence[float],
                 cut_hi: Sequence[float]) -> list[tuple[Vec3, Vec3]]:
    """The box [lo, hi] minus [cut_lo, cut_hi] (a part of it), as up to six disjoint slabs.

    Slabs are cut off along x, then y, then z, each below the cut before the one above it;
    what is left at the end is the cut itself. Each slab is a `(lo, hi)` pair [m].

    Args:
        lo: the box's lower corner [m].
        hi: its upper corner [m].
        cut_lo: the cut's lower corner, inside the box [m].
        cut_hi: the cut's upper corner, inside the box [m].

    Returns:
        The slabs, none when the cut is the whole box.
    """
    out: list[tuple[Vec3, Vec3]] = []
    rest_lo, rest_hi = list(lo), list(hi)
    for axis in range(3):
        if rest_lo[axis] < cut_lo[axis]:
            top = rest_hi.copy()
            top[axis] = cut_lo[axis]
            out.append(((rest_lo[0], rest_lo[1], rest_lo[2]), (top[0], top[1], top[2])))
            rest_lo[axis] = cut_lo[axis]
        if cut_hi[axis] < rest_hi[axis]:
            bottom = rest_lo.copy()
            bottom[axis] = cut_hi[axis]
            out.append(((bottom[0], bottom[1], bottom[2]), (rest_hi[0], rest_hi[1], rest_hi[2])))
            rest_hi[axis] = cut_hi[axis]
    return out
