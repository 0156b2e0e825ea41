"""AABB culling for clearance: boxes as arrays, gaps and overlaps in numpy, what is left to measure.

`ClearanceChecker` bounds every pair of a path by axis-aligned boxes (a hair larger than exact),
all samples at once; only the pairs these bounds cannot clear are measured exactly with coal.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple, cast

import coal
import numpy as np

from robot.boxes import Box


def half_extents(shape: coal.CollisionGeometry) -> np.ndarray:
    """Half extents of a box's or a cylinder's bounding box in its own frame [m].

    Args:
        shape: a coal box or cylinder (the arm's collision geometry).

    Returns:
        (3,) half extents [m].

    Raises:
        TypeError: any other kind of shape.
    """
    if isinstance(shape, coal.Box):
        return np.asarray(shape.halfSide, dtype=float)
    if isinstance(shape, coal.Cylinder):
        return np.array([shape.radius, shape.radius, shape.halfLength])
    raise TypeError(f"only box and cylinder collision geometry is supported, got {type(shape)}")


def aabb_sq_gaps(glo: np.ndarray, ghi: np.ndarray, blo: np.ndarray, bhi: np.ndarray) -> np.ndarray:
    """Squared lower bounds on the distance between AABBs, a row per sample: (G, N, 3) vs (B, 3).

    The square root of an entry is the gap numpy's `norm` gives, bit for bit: each axis's gap
    clamped at 0, squared, and summed x, then y, then z (as `add.reduce` sums three). Left
    squared, because a row's smallest gap is the root of its smallest square (the root is
    monotone), and only the rows that need exact work are rooted.

    Args:
        glo: the geometries' lower corners (G, N, 3) at each of N samples [m].
        ghi: their upper corners [m].
        blo: the boxes' lower corners (B, 3) [m].
        bhi: their upper corners [m].

    Returns:
        (N, G * B) squared gaps [m^2], 0 where they overlap; entry g * B + b is geometry g to
        box b.
    """
    # axis-major (3, N, G, B): each axis's term is one contiguous block
    lo_t = np.ascontiguousarray(glo.transpose(2, 1, 0))[..., None]
    hi_t = np.ascontiguousarray(ghi.transpose(2, 1, 0))[..., None]
    gap = np.maximum(blo.T[:, None, None, :] - hi_t, lo_t - bhi.T[:, None, None, :])
    np.maximum(gap, 0.0, out=gap)
    gap *= gap
    sq = gap[0] + gap[1]
    sq += gap[2]
    return sq.reshape(len(sq), -1)


def aabb_touch(glo: np.ndarray, ghi: np.ndarray, blo: np.ndarray, bhi: np.ndarray) -> np.ndarray:
    """AABBs overlap or touch: (..., G, 3) vs (B, 3) -> (..., G, B) bool (= a zero gap).

    Args:
        glo: the geometries' lower corners (..., G, 3) [m].
        ghi: their upper corners [m].
        blo: the boxes' lower corners (B, 3) [m].
        bhi: their upper corners [m].

    Returns:
        (..., G, B), True where a geometry's box meets a box.
    """
    return np.asarray(((blo <= ghi[..., None, :]) & (glo[..., None, :] <= bhi)).all(axis=-1))


class Boxes:
    """Axis-aligned boxes as arrays for vectorised culling; coal shapes built when first queried."""

    def __init__(self, boxes: Sequence[Box]):
        self.boxes = tuple(boxes)
        self.lo = np.array([b.lo for b in boxes], dtype=float).reshape(-1, 3)
        self.hi = np.array([b.hi for b in boxes], dtype=float).reshape(-1, 3)
        self.tol = np.array([b.tolerance_m for b in boxes], dtype=float)
        self._coal: dict[int, tuple[coal.Box, coal.Transform3s]] = {}

    def coal(self, j: int) -> tuple[coal.Box, coal.Transform3s]:
        """Box j as a coal shape and pose.

        Args:
            j: the box's index.

        Returns:
            Its coal shape and its pose in the site frame (made once).
        """
        shape_pose = self._coal.get(j)
        if shape_pose is None:
            b = self.boxes[j]
            shape_pose = self._coal[j] = (
                coal.Box(np.asarray(b.size, dtype=float)),
                coal.Transform3s(np.eye(3), b.centre),
            )
        return shape_pose


class Candidates(NamedTuple):
    """What AABB culling left to measure exactly at each sample of a path."""

    gmin: list[float]  # per sample, the smallest obstacle AABB gap (inf: no obstacles)
    sq_gaps: np.ndarray  # (N, G * B) squared gaps of (moving geometry, box) (`aabb_sq_gaps`)
    soil: list[Sequence[tuple[int, int]]]  # per sample, (geometry, soil box) pairs to measure
    self_: list[Sequence[tuple[int, int]]]  # per sample, (tool or arm, other) pairs to measure

    def gaps_at(self, k: int) -> tuple[list[float], list[int]]:
        """Sample k's obstacle gaps [m], and their flat indices (geometry * boxes + box) by gap.

        A row's argsort is that row of the whole array's argsort, bit for bit.

        Args:
            k: the sample.

        Returns:
            The gaps, and the order to measure their pairs in.
        """
        row = np.sqrt(self.sq_gaps[k])
        return row.tolist(), np.argsort(row).tolist()


def by_sample(
    touch: np.ndarray, pairs: list[tuple[int, int]], n: int
) -> list[Sequence[tuple[int, int]]]:
    """Per sample, the pairs whose boxes touch there, in pair order.

    Args:
        touch: (P, N) whether pair p's boxes touch at sample k.
        pairs: the P pairs, in order.
        n: the number of samples N.

    Returns:
        Per sample, its touching pairs in pair order.
    """
    at: list[list[tuple[int, int]]] = [[] for _ in range(n)]
    ks, cs = np.nonzero(touch.T)  # sample-major: each sample's pairs ascending
    for k, c in zip(ks.tolist(), cs.tolist(), strict=True):
        at[k].append(pairs[c])
    return cast(list[Sequence[tuple[int, int]]], at)
