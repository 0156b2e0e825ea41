"""Tests of rex_bt.behaviours.bench_stretch: a bench serves the failed piece and its hole below."""

from __future__ import annotations

from rex_bt.behaviours.bench_stretch import over_stretch, stretch_end
from rex_bt.strategies import Piece
from rex_bt.world.geometry import Cuboid
from robot.clearance import Box
from robot.graze import Graze


def _layer(x0: float, z_top: float) -> Piece:
    return Piece(Cuboid((x0, 0.0, z_top - 0.1), (x0 + 0.1, 0.1, z_top)), "down")


def _graze(side: str, z_lo: float, x0: float = 0.0, link: str = "secondary") -> Graze:
    return Graze(link, Box((x0, 0.0, z_lo), (x0 + 0.05, 0.05, 0.0), f"{link} graze"), False,
                 -z_lo, side)


def test_the_stretch_ends_at_the_deepest_piece_ahead_in_the_same_hole() -> None:
    """Of the pieces ahead, the deepest one under the failed piece's footprint ends the stretch."""
    failed = _layer(0.0, -0.5)
    ahead = [_layer(0.0, -0.6), _layer(0.0, -0.7), _layer(1.0, -1.5), _layer(0.0, -0.4)]
    assert stretch_end(failed, ahead) == ahead[1]
    assert stretch_end(failed, [_layer(1.0, -1.5), _layer(0.0, -0.4)]) is None


def test_grazes_over_the_stretch_join_side_by_side_and_keep_the_deeper_link() -> None:
    """Each side's soil is the hull of the piece's and the deepest piece's; new sides are kept."""
    own = (_graze("-x", -0.5), _graze("+y", -0.2, link="flange"))
    deeper = (_graze("-x", -0.9, x0=-0.1), _graze("+x", -0.8))
    joined = {g.side: g for g in over_stretch(own, deeper)}
    assert set(joined) == {"-x", "+y", "+x"}
    assert joined["-x"].soil.lo == (-0.1, 0.0, -0.9) and joined["-x"].soil.hi == (0.05, 0.05, 0.0)
    assert joined["-x"].depth_m == 0.9 and joined["+y"] == own[1]
    assert [g.side for g in over_stretch(own, deeper)] == ["-x", "+x", "+y"]  # deepest first
