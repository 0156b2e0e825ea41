"""Tests of rex_bt.world.geometry: two-point <-> face, clipping, union volume, extension."""

import itertools

import numpy as np
import pytest

from rex_bt.errors import GeometryError
from rex_bt.world.geometry import (
    Cuboid,
    TwoPoint,
    clip,
    clip_all,
    cuboid_to_two_point,
    ends_on_site_faces,
    extend_out_of_site,
    inflate,
    intersection,
    two_point_to_cuboid,
    union_volume,
)

SITE = Cuboid((0.0, 0.0, -1.5), (1.5, 1.5, 0.0))


def test_two_point_along_x_to_faces() -> None:
    """A pipe along x becomes the box its axis and section span (width in y, height in z)."""
    tp = TwoPoint((0.0, 0.9, -1.2), (1.5, 0.9, -1.2), (0.1, 0.2))
    c = two_point_to_cuboid(tp)
    assert c.lo == pytest.approx((0.0, 0.85, -1.3))
    assert c.hi == pytest.approx((1.5, 0.95, -1.1))


def test_two_point_along_y_reversed_points() -> None:
    """Points given from high to low along y give the same box."""
    a = two_point_to_cuboid(TwoPoint((0.7, 1.5, -0.5), (0.7, 0.0, -0.5), (0.1, 0.1)))
    b = two_point_to_cuboid(TwoPoint((0.7, 0.0, -0.5), (0.7, 1.5, -0.5), (0.1, 0.1)))
    assert a == b
    assert a.size == pytest.approx((0.1, 1.5, 0.1))


@pytest.mark.parametrize("axis", [0, 1, 2])
def test_round_trip_face_two_point_face(axis: int) -> None:
    """Face -> two-point -> face returns the same cuboid along any axis."""
    c = Cuboid((0.1, 0.2, -0.9), (0.4, 0.8, -0.3))
    tp = cuboid_to_two_point(c, axis)
    assert tp.axis == axis
    back = two_point_to_cuboid(tp)
    assert back.lo == pytest.approx(c.lo)
    assert back.hi == pytest.approx(c.hi)


def test_default_axis_is_longer_horizontal_edge() -> None:
    """Without an axis, the two-point form runs along the longer horizontal edge."""
    tp = cuboid_to_two_point(Cuboid((0.0, 0.0, -1.0), (0.1, 1.5, -0.9)))
    assert tp.axis == 1
    assert tp.start == pytest.approx((0.05, 0.0, -0.95))
    assert tp.section_m == pytest.approx((0.1, 0.1))


def test_two_point_must_run_along_one_axis() -> None:
    """A diagonal or zero-length axis is refused."""
    with pytest.raises(GeometryError):
        TwoPoint((0.0, 0.0, 0.0), (1.0, 1.0, 0.0), (0.1, 0.1))
    with pytest.raises(GeometryError):
        TwoPoint((0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (0.1, 0.1))
    with pytest.raises(GeometryError):
        TwoPoint((0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 0.1))


def test_clip_to_site() -> None:
    """Clipping keeps the part inside the bounds and drops what is wholly outside."""
    pipe = Cuboid((-0.5, 0.5, -1.0), (2.0, 0.6, -0.9))
    assert clip(pipe, SITE) == Cuboid((0.0, 0.5, -1.0), (1.5, 0.6, -0.9))
    outside = Cuboid((2.0, 0.0, -1.0), (3.0, 1.0, -0.5))
    assert clip(outside, SITE) is None
    assert clip_all([pipe, outside], SITE) == [Cuboid((0.0, 0.5, -1.0), (1.5, 0.6, -0.9))]


def test_intersection_and_inflate() -> None:
    """Intersection is the common box; touching is no intersection; inflation grows every face."""
    a = Cuboid((0.0, 0.0, -1.0), (1.0, 1.0, 0.0))
    b = Cuboid((0.5, 0.5, -0.5), (2.0, 2.0, 1.0))
    assert intersection(a, b) == Cuboid((0.5, 0.5, -0.5), (1.0, 1.0, 0.0))
    assert intersection(a, Cuboid((1.0, 0.0, -1.0), (2.0, 1.0, 0.0))) is None
    grown = inflate(a, 0.1)
    assert grown.lo == pytest.approx((-0.1, -0.1, -1.1))
    assert grown.hi == pytest.approx((1.1, 1.1, 0.1))


def _brute_force_volume(boxes: list[Cuboid], n: int) -> float:
    """Count unit cells of an n^3 grid covered by integer boxes."""
    grid = np.zeros((n, n, n), dtype=bool)
    for c in boxes:
        lo = [int(v) for v in c.lo]
        hi = [int(v) for v in c.hi]
        grid[lo[0] : hi[0], lo[1] : hi[1], lo[2] : hi[2]] = True
    return float(grid.sum())


@pytest.mark.parametrize("seed", range(20))
def test_union_volume_matches_brute_force_grid(seed: int) -> None:
    """The exact union volume of overlapping integer boxes equals a cell count on a grid."""
    rng = np.random.default_rng(seed)
    boxes = []
    for _ in range(int(rng.integers(1, 12))):
        lo = rng.integers(0, 15, size=3)
        size = rng.integers(1, 8, size=3)
        hi = np.minimum(lo + size, 20)
        boxes.append(Cuboid(tuple(float(v) for v in lo), tuple(float(v) for v in hi)))  # type: ignore[arg-type]
    assert union_volume(boxes) == pytest.approx(_brute_force_volume(boxes, 20))


def test_union_volume_edge_cases() -> None:
    """Empty, duplicate and nested boxes count once."""
    a = Cuboid((0.0, 0.0, 0.0), (1.0, 2.0, 3.0))
    assert union_volume([]) == 0.0
    assert union_volume([a, a]) == pytest.approx(6.0)
    assert union_volume([a, Cuboid((0.2, 0.2, 0.2), (0.5, 0.5, 0.5))]) == pytest.approx(6.0)
    assert union_volume(itertools.repeat(Cuboid((0, 0, 0), (0, 1, 1)), 3)) == 0.0


def test_extend_pipeline_through_both_site_faces() -> None:
    """A pipe running the site's length is extended beyond both faces along its axis only."""
    pipe = Cuboid((0.0, 0.85, -1.3), (1.5, 0.95, -1.1))
    assert ends_on_site_faces(pipe, SITE, 0) == (0, 1)
    out = extend_out_of_site(pipe, SITE, 0.5)
    assert out == Cuboid((-0.5, 0.85, -1.3), (2.0, 0.95, -1.1))


def test_extend_only_the_touching_end() -> None:
    """An object ending inside the site keeps that end; one passing the face keeps its own end."""
    stub = Cuboid((0.0, 0.5, -1.0), (0.8, 0.6, -0.9))
    assert extend_out_of_site(stub, SITE, 0.3) == Cuboid((-0.3, 0.5, -1.0), (0.8, 0.6, -0.9))
    long = Cuboid((0.7, -1.0, -1.0), (0.8, 1.5, -0.9))
    assert extend_out_of_site(long, SITE, 0.3) == Cuboid((0.7, -1.0, -1.0), (0.8, 1.8, -0.9))
    inner = Cuboid((0.2, 0.2, -1.0), (0.8, 0.3, -0.9))
    assert extend_out_of_site(inner, SITE, 0.3) == inner
