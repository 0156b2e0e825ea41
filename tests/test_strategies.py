"""Element, sequence and volume control cover the same volume and differ only in their work."""

from __future__ import annotations

import pytest

from rex_bt.record.tally import Tally
from rex_bt.strategies import STRATEGIES, make_strategy
from rex_bt.world.geometry import Cuboid, union_volume
from rex_bt.world_model.model import WorldModel
from rex_bt.world_model.objects import KnownObject

SITE = Cuboid((0.0, 0.0, -1.524), (1.524, 1.524, 0.0))
DOMAIN = Cuboid((0.0, 0.0, -1.4), (0.53, 0.66, -0.49))
ELEMENT = (0.3048, 0.3048, 0.1524)


def _model(*objects: KnownObject) -> WorldModel:
    model = WorldModel(SITE, "target")
    for obj in objects:
        model.objects[obj.name] = obj
    return model


PIPE = KnownObject("pipe", "obstruction", Cuboid((0.45, 0.0, -0.8), (0.55, 1.524, -0.7)),
                   0.01, "detected", "radar")


@pytest.mark.parametrize("heading", ["down", "+y", "-x"])
def test_all_strategies_cover_the_same_volume(heading: str) -> None:
    """The three strategies' pieces are disjoint and add up to the domain."""
    for name in STRATEGIES:
        pieces = make_strategy(name).commands(DOMAIN, heading, ELEMENT, _model(), {}, Tally(), "d")
        total = sum(p.volume.volume for p in pieces)
        assert total == pytest.approx(DOMAIN.volume, rel=1e-9), name
        assert union_volume([p.volume for p in pieces]) == pytest.approx(total, rel=1e-9), name


def test_supervisor_work_falls_from_element_to_sequence_to_volume() -> None:
    """Element control commands (and clips) most, volume control least."""
    counts = {}
    for name in STRATEGIES:
        tally = Tally()
        pieces = make_strategy(name).commands(DOMAIN, "down", ELEMENT, _model(PIPE),
                                              {"pipe": 0.0}, tally, "d")
        counts[name] = (len(pieces), tally.clips)
    assert counts["element"][0] > counts["sequence"][0] > counts["volume"][0] >= 1
    assert counts["element"][1] > counts["sequence"][1] > counts["volume"][1]


def test_no_piece_enters_a_tolerance_zone() -> None:
    """Every piece is clear of the known object's envelope grown by the zone width."""
    zone = PIPE.envelope.inflated(0.1)
    for name in STRATEGIES:
        pieces = make_strategy(name).commands(DOMAIN, "down", ELEMENT, _model(PIPE),
                                              {"pipe": 0.1}, Tally(), "d")
        assert pieces, name
        assert all(not p.volume.overlaps(zone) for p in pieces), name
        kept = sum(p.volume.volume for p in pieces)
        cut = DOMAIN.intersection(zone)
        assert cut is not None
        assert kept == pytest.approx(DOMAIN.volume - cut.volume, rel=1e-9), name


def test_a_pipe_running_out_of_the_site_is_extended_once_per_scope() -> None:
    """Element control extends the pipeline for each domain; volume control once per run."""
    element, volume = make_strategy("element"), make_strategy("volume")
    t_el, t_vol = Tally(), Tally()
    for scope in ("a", "b"):
        element.commands(DOMAIN, "down", ELEMENT, _model(PIPE), {"pipe": 0.0}, t_el, scope)
        volume.commands(DOMAIN, "down", ELEMENT, _model(PIPE), {"pipe": 0.0}, t_vol, scope)
    assert t_el.extensions == 2
    assert t_vol.extensions == 1


def test_layers_go_top_down_when_digging_down() -> None:
    """The first element is at the top of the domain, the last at its bottom."""
    pieces = make_strategy("element").commands(DOMAIN, "down", ELEMENT, _model(), {}, Tally(), "d")
    assert pieces[0].volume.hi[2] == pytest.approx(DOMAIN.hi[2])
    assert pieces[-1].volume.lo[2] == pytest.approx(DOMAIN.lo[2])
