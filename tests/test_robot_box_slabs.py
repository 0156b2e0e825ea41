"""Box minus box: disjoint slabs that fill exactly the rest, the same in both layers."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from rex_bt.record.tally import Tally
from rex_bt.strategies import _subtract
from rex_bt.world.geometry import Cuboid
from robot.box_slabs import slabs_around
from robot.clearance import Box, subtract

coord = st.integers(min_value=0, max_value=8).map(lambda k: k * 0.25)


def _box(a: tuple[float, ...], b: tuple[float, ...]) -> tuple[tuple[float, ...], tuple[float, ...]]:
    return tuple(map(min, a, b)), tuple(map(max, a, b))


def _volume(lo: tuple[float, ...], hi: tuple[float, ...]) -> float:
    return max(hi[0] - lo[0], 0) * max(hi[1] - lo[1], 0) * max(hi[2] - lo[2], 0)


@given(st.tuples(coord, coord, coord), st.tuples(coord, coord, coord),
       st.tuples(coord, coord, coord), st.tuples(coord, coord, coord))
def test_slabs_fill_the_box_less_the_cut_disjointly(a, b, c, d) -> None:  # type: ignore[no-untyped-def]
    """The slabs' volumes add up to the box less its common part with the cut, none overlaps."""
    lo, hi = _box(a, b)
    clo, chi = _box(c, d)
    ilo, ihi = tuple(map(max, lo, clo)), tuple(map(min, hi, chi))
    if any(x >= y for x, y in zip(ilo, ihi, strict=True)):
        return
    slabs = slabs_around(lo, hi, ilo, ihi)
    assert len(slabs) <= 6
    total = sum(_volume(s_lo, s_hi) for s_lo, s_hi in slabs)
    assert abs(total - (_volume(lo, hi) - _volume(ilo, ihi))) < 1e-9
    for i, (alo, ahi) in enumerate(slabs):
        inner = (tuple(map(max, alo, ilo)), tuple(map(min, ahi, ihi)))
        assert _volume(*inner) == 0.0  # outside the cut
        for blo, bhi in slabs[i + 1:]:
            assert _volume(tuple(map(max, alo, blo)), tuple(map(min, ahi, bhi))) == 0.0


def test_the_supervisor_and_the_machine_subtract_alike() -> None:
    """`strategies._subtract` (cuboids, one clip) and `clearance.subtract` give the same pieces."""
    outer, cut = ((0.0, 0.0, -1.5), (1.5, 1.5, 0.0)), ((0.4, -1.0, -0.9), (0.9, 0.7, -0.2))
    tally = Tally()
    cuboids = _subtract(Cuboid(*outer), Cuboid(*cut), tally)
    boxes = subtract(Box(*outer), Box(*cut))
    assert tally.clips == 1
    assert [(c.lo, c.hi) for c in cuboids] == [(tuple(b.lo), tuple(b.hi)) for b in boxes]
    assert len(cuboids) == 5


@given(st.tuples(coord, coord, coord), st.tuples(coord, coord, coord),
       st.tuples(coord, coord, coord), st.tuples(coord, coord, coord),
       st.tuples(coord, coord, coord))
def test_a_box_apart_from_the_cut_is_returned_itself(a, b, c, d, shift) -> None:  # type: ignore[no-untyped-def]
    """A box apart from the cut, touching it or empty is given back itself; others, slabs.

    The early answer (apart along one axis) agrees with the common part's own emptiness.
    """
    lo, hi = a, tuple(x + s for x, s in zip(b, shift, strict=True))  # may be empty
    box, cut = Box(lo, hi), Box(*_box(c, d))
    ilo, ihi = tuple(map(max, lo, cut.lo)), tuple(map(min, hi, cut.hi))
    pieces = subtract(box, cut)
    if any(x >= y for x, y in zip(ilo, ihi, strict=True)):
        assert pieces == [box] and pieces[0] is box
    else:
        assert pieces == [Box(s_lo, s_hi) for s_lo, s_hi in slabs_around(lo, hi, ilo, ihi)]
