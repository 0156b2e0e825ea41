"""`rex reach` prints depth positive down, never a float's residue or a negative depth."""

from __future__ import annotations

from rex_bt.commands.reach_table import depth_m, missed_text
from robot.reach import DepthBand, ReachShare


def _share(*bands: tuple[float, float]) -> ReachShare:
    return ReachShare("secondary", "+x", 0.9, 100, 0.1,
                      tuple(DepthBand(lo, hi, 0.5, None) for lo, hi in bands))


def test_missed_bands_are_depths_positive_down() -> None:
    """A band at the surface (z -7.1e-15) to 4 ft down reads `at depths 0 in..4 ft`."""
    text = missed_text(_share((-0.3048, -7.1e-15), (-1.2192, -0.9144)), None)
    assert text == "  missed in 2 depth bands, at depths 0 in..4 ft"
    assert "e-" not in text and "-" not in text.split("at depths")[1].replace("..", "")


def test_depth_is_never_negative() -> None:
    """A z a float's width above the surface is depth 0; a z of -1.5 m is depth 1.5 m."""
    assert depth_m(7.1e-15) == 0.0 and depth_m(-7.1e-15) == 0.0
    assert depth_m(-1.5) == 1.5


def test_metric_world_depths_in_its_unit() -> None:
    """A metric world's bands read in its unit, depth positive."""
    assert missed_text(_share((-2.0, -1.0)), "m") == "  missed in 1 depth bands, at depths 1 m..2 m"
