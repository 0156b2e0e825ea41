"""The replay panel's boxes read as the listing does: depth positive down, never a negative z."""

from __future__ import annotations

from rex_bt.viz.replay_data import box_text
from rex_bt.world.geometry import Cuboid


def test_a_buried_box_reads_with_its_depth_positive() -> None:
    """A pipe centred 0.77 m below the surface reads `depth 0.77 m`, with no minus sign."""
    pipe = Cuboid((0.74, 0.0, -0.79), (0.79, 1.52, -0.75))
    text = box_text(pipe)
    assert text == "x 0.77, y 0.76, depth 0.77 m, 0.05 x 1.52 x 0.04 m"
    assert "-" not in text
