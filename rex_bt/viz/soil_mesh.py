"""The soil's exposed faces as a triangle mesh: face-culled and greedily merged into rectangles.

A cell face is exposed when the cell is soil and its neighbour across that face is neither soil
nor a buried object (objects hide the soil they touch; they are drawn as boxes of their own).
Faces on the grid's boundary count as exposed, so the untouched site reads as a block of soil.
Merging runs of faces along one axis, then runs of equal runs along the next, keeps the mesh to
a few hundred rectangles for a whole excavation instead of one quad per cell.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

BoolGrid = npt.NDArray[np.bool_]
Region = tuple[slice, slice, slice]


@dataclass(frozen=True)
class Mesh:
    """Vertices [m, site frame] (N x 3, float32) and triangles (M x 3 vertex indices, uint32)."""

    vertices: npt.NDArray[np.float32]
    faces: npt.NDArray[np.uint32]

    @property
    def is_empty(self) -> bool:
        """True when there is nothing to draw."""
        return len(self.faces) == 0


def exposed_faces(solid: BoolGrid, blocking: BoolGrid) -> list[BoolGrid]:
    """Six masks, one per outward direction (-x, +x, -y, +y, -z, +z): cell faces to draw."""
    if solid.shape != blocking.shape:
        raise ValueError(f"{solid.shape=} but {blocking.shape=}")
    masks: list[BoolGrid] = []
    for axis in range(3):
        for side in (-1, 1):
            # the neighbour of cell i across this face, padded with "open" beyond the grid
            neighbour = np.zeros_like(blocking)
            src = [slice(None)] * 3
            dst = [slice(None)] * 3
            if side < 0:
                dst[axis], src[axis] = slice(1, None), slice(None, -1)
            else:
                dst[axis], src[axis] = slice(None, -1), slice(1, None)
            neighbour[tuple(dst)] = blocking[tuple(src)]
            masks.append(solid & ~neighbour)
    return masks


def _rectangles(mask: BoolGrid) -> npt.NDArray[np.int64]:
    """Greedy rectangles of a stack of 2-D masks [layer, u, v]: rows (layer, u0, u1, v0, v1)."""
    padded = np.zeros((mask.shape[0], mask.shape[1], mask.shape[2] + 2), dtype=np.int8)
    padded[:, :, 1:-1] = mask
    step = np.diff(padded, axis=2)
    layer, u, v0 = np.nonzero(step == 1)
    _, _, v1 = np.nonzero(step == -1)  # same row-major order, so ends pair with starts
    if layer.size == 0:
        return np.zeros((0, 5), dtype=np.int64)
    order = np.lexsort((u, v1, v0, layer))
    layer, u, v0, v1 = layer[order], u[order], v0[order], v1[order]
    same = np.zeros(layer.size, dtype=bool)
    same[1:] = (
        (layer[1:] == layer[:-1]) & (v0[1:] == v0[:-1]) & (v1[1:] == v1[:-1])
        & (u[1:] == u[:-1] + 1)
    )
    rect = np.cumsum(~same) - 1
    starts = np.flatnonzero(~same)
    ends = np.append(starts[1:], layer.size) - 1
    out = np.stack([layer[starts], u[starts], u[ends] + 1, v0[starts], v1[starts]], axis=1)
    assert out.shape[0] == rect[-1] + 1
    return out.astype(np.int64)


def faces_mesh(
    masks: list[BoolGrid], origin_m: tuple[float, float, float], resolution_m: float,
    region: Region | None = None,
) -> Mesh:
    """Mesh of the exposed faces of the cells in `region` (all cells when None)."""
    region = region or (slice(None), slice(None), slice(None))
    offset = [s.start or 0 for s in region]
    verts: list[npt.NDArray[np.float64]] = []
    for index, mask in enumerate(masks):
        axis, side = divmod(index, 2)
        sub = mask[region]
        if not sub.any():
            continue
        u_axis, v_axis = (axis + 1) % 3, (axis + 2) % 3  # cyclic, so e_axis = e_u x e_v
        rects = _rectangles(np.transpose(sub, (axis, u_axis, v_axis)))
        plane = rects[:, 0] + offset[axis] + side  # side 0 is the min face, 1 the max face
        u0, u1 = rects[:, 1] + offset[u_axis], rects[:, 2] + offset[u_axis]
        v0, v1 = rects[:, 3] + offset[v_axis], rects[:, 4] + offset[v_axis]
        corners = [(u0, v0), (u1, v0), (u1, v1), (u0, v1)]
        if side == 0:
            corners.reverse()  # outward normal -axis: wind the other way
        quad = np.zeros((rects.shape[0], 4, 3))
        for c, (cu, cv) in enumerate(corners):
            quad[:, c, axis], quad[:, c, u_axis], quad[:, c, v_axis] = plane, cu, cv
        verts.append(quad.reshape(-1, 3))
    if not verts:
        return Mesh(np.zeros((0, 3), np.float32), np.zeros((0, 3), np.uint32))
    cells = np.concatenate(verts)
    vertices = (np.asarray(origin_m) + cells * resolution_m).astype(np.float32)
    n_quads = len(cells) // 4
    base = (np.arange(n_quads) * 4)[:, None]
    faces = np.concatenate([base + np.array([0, 1, 2]), base + np.array([0, 2, 3])], axis=1)
    faces = faces.reshape(-1, 3)
    return Mesh(vertices, faces.astype(np.uint32))
