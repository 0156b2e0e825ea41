"""The keyhole's probe stretch and the auger layers' wording (knowledge/keyhole_trench.py)."""

from __future__ import annotations

from rex_bt.knowledge.keyhole_trench import depths, inches, probe_opened, probe_stretch
from rex_bt.knowledge.trench import AugerBlock


def _block(along: tuple[float, float], stops: tuple[str, ...] = ("gas",),
           across: tuple[float, float] = (-0.2, 0.2)) -> AugerBlock:
    return AugerBlock(1, along, across, (-1.0, 0.0), stops, stops)


def test_the_probe_takes_one_auger_length_at_the_start_of_a_long_block() -> None:
    """A block longer than two auger lengths gives a probe one auger length long at its start."""
    assert probe_stretch([_block((0.5, 3.0))], "gas", (0.0, 3.0), 0.3) == (0.5, 0.8)


def test_the_probe_takes_a_short_block_whole() -> None:
    """A block shorter than two auger lengths is probed whole, so no stub is left behind."""
    assert probe_stretch([_block((0.0, 0.5))], "gas", (0.0, 3.0), 0.3) == (0.0, 0.5)


def test_no_probe_where_no_block_reaches_the_target() -> None:
    """Blocks that stop above other zones, or are shorter than the auger, give no probe."""
    blocks = [_block((0.0, 2.0), stops=("water",)), _block((2.0, 2.2))]
    assert probe_stretch(blocks, "gas", (0.0, 3.0), 0.3) is None


def test_the_probe_is_open_only_where_one_block_covers_it() -> None:
    """The opened across range is the block's that covers the whole probe, else none."""
    blocks = [_block((0.0, 1.0), across=(-0.3, 0.3))]
    assert probe_opened(blocks, "gas", (0.2, 0.5)) == (-0.3, 0.3)
    assert probe_opened(blocks, "gas", (0.8, 1.2)) is None


def test_depths_read_from_the_surface_down() -> None:
    """A z span below a surface at 0 reads as inches below it, shallow end first."""
    assert inches(0.3048) == "12 in"
    assert depths((-0.508, 0.0), 0.0) == "from 0 in to 20 in deep"
