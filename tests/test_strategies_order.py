"""How the strategies cut and order a domain: tool-sized elements, raster order, faces, the site."""

from __future__ import annotations

import pytest

from rex_bt.record.tally import Tally
from rex_bt.strategies import Piece, make_strategy
from rex_bt.world.geometry import Cuboid
from rex_bt.world_model.model import WorldModel
from rex_bt.world_model.objects import KnownObject

SITE = Cuboid((0.0, 0.0, -1.524), (1.524, 1.524, 0.0))
# 0.95 x 0.65 x 0.35 m: 3 x 2 x 2 elements of the reach below (none narrower than the reach).
DOMAIN = Cuboid((0.1, 0.2, -0.55), (1.05, 0.85, -0.2))
ELEMENT = (0.3, 0.3, 0.15)  # the tool's reach: along a row, across rows, in depth [m]


def _pieces(strategy: str, heading: str, domain: Cuboid = DOMAIN,
            model: WorldModel | None = None, zones: dict[str, float] | None = None
            ) -> list[Piece]:
    return make_strategy(strategy).commands(domain, heading, ELEMENT, model or WorldModel(
        SITE, "target"), zones or {}, Tally(), "d")


def _sizes(pieces: list[Piece], axis: int) -> set[float]:
    return {round(p.volume.size[axis], 9) for p in pieces}


def test_elements_are_the_fewest_no_narrower_than_the_tool() -> None:
    """Digging down, elements split each side into equal parts at least the tool's reach wide."""
    pieces = _pieces("element", "down")
    assert len(pieces) == 3 * 2 * 2
    # rows run the longer side (x, 0.95 m: 3 of 0.3167), across them y (0.65 m: 2 of 0.325)
    assert _sizes(pieces, 0) == {round(0.95 / 3, 9)}
    assert _sizes(pieces, 1) == {round(0.65 / 2, 9)}
    assert _sizes(pieces, 2) == {round(0.35 / 2, 9)}


def test_elements_are_worked_one_neighbour_at_a_time_layer_by_layer() -> None:
    """Within a layer each element shares a face with the one before (a boustrophedon raster)."""
    pieces = _pieces("element", "down")
    per_layer = 6
    for k in range(1, len(pieces)):
        if k % per_layer == 0:
            assert pieces[k].volume.hi[2] < pieces[k - 1].volume.hi[2]  # the next layer down
            continue
        a, b = pieces[k - 1].volume, pieces[k].volume
        touching = [a.hi[i] == pytest.approx(b.lo[i]) or b.hi[i] == pytest.approx(a.lo[i])
                    for i in range(3)]
        same = [a.lo[i] == pytest.approx(b.lo[i]) for i in range(3)]
        assert sum(touching) == 1 and sum(same) == 2, (k, a, b)


@pytest.mark.parametrize(("heading", "axis", "first_face"), [
    ("+x", 0, "lo"), ("-x", 0, "hi"), ("+y", 1, "lo"), ("-y", 1, "hi")])
def test_a_face_is_advanced_from_the_side_the_tool_meets_first(heading: str, axis: int,
                                                               first_face: str) -> None:
    """Advancing along a heading, the first slice is the one at the face the tool starts from."""
    for strategy in ("element", "sequence"):
        pieces = _pieces(strategy, heading)
        first = pieces[0].volume
        face = DOMAIN.lo[axis] if first_face == "lo" else DOMAIN.hi[axis]
        got = first.lo[axis] if first_face == "lo" else first.hi[axis]
        assert got == pytest.approx(face), strategy


def test_advancing_a_face_works_each_slice_top_down() -> None:
    """In each slice across the heading the first piece is at the top, the last at the bottom."""
    tall = Cuboid((0.1, 0.2, -0.85), (1.05, 0.85, -0.2))  # 0.65 m deep: two rows of 0.3 m
    pieces = _pieces("element", "+y", tall)
    slices: dict[float, list[Cuboid]] = {}
    for p in pieces:
        slices.setdefault(round(p.volume.lo[1], 9), []).append(p.volume)
    assert len(slices) == 4  # 0.65 m along the heading in 0.15 m slices
    for volumes in slices.values():
        assert volumes[0].hi[2] == pytest.approx(tall.hi[2])
        assert volumes[-1].lo[2] == pytest.approx(tall.lo[2])
        tops = [v.hi[2] for v in volumes]
        assert tops == sorted(tops, reverse=True)


def test_sequence_strips_run_the_domain_s_longer_side() -> None:
    """Sequence control's strips each span the domain's whole longer horizontal side (x here)."""
    pieces = _pieces("sequence", "down")
    assert len(pieces) == 2 * 2  # 2 strips across y, 2 layers
    assert all((p.volume.lo[0], p.volume.hi[0]) == pytest.approx((DOMAIN.lo[0], DOMAIN.hi[0]))
               for p in pieces)


def test_pieces_stay_on_the_site_and_slivers_are_dropped() -> None:
    """A domain over the site's edge is cut at it; a zone leaving a 0.5 mm sliver drops it."""
    over = Cuboid((1.2, 0.2, -0.3), (1.8, 0.5, 0.0))
    pieces = _pieces("volume", "down", over)
    assert [p.volume for p in pieces] == [Cuboid((1.2, 0.2, -0.3), (1.524, 0.5, 0.0))]
    model = WorldModel(SITE, "target")
    rock = Cuboid((0.1005, 0.0, -1.0), (1.5, 1.5, 0.0))  # all of DOMAIN but its first 0.5 mm
    model.objects["rock"] = KnownObject("rock", "obstruction", rock, 0.0, "detected", "radar")
    assert _pieces("volume", "down", model=model, zones={"rock": 0.0}) == []


def test_only_a_pipe_running_out_of_the_site_is_extended() -> None:
    """A pipe ending inside the site is not a pipeline through it: no extension is counted."""
    model = WorldModel(SITE, "target")
    short = Cuboid((0.4, 0.45, -0.5), (0.8, 0.55, -0.4))  # along x, both ends inside the site
    model.objects["stub"] = KnownObject("stub", "obstruction", short, 0.01, "detected", "radar")
    tally = Tally()
    pieces = make_strategy("volume").commands(DOMAIN, "down", ELEMENT, model, {"stub": 0.05},
                                              tally, "d")
    assert pieces and tally.extensions == 0
