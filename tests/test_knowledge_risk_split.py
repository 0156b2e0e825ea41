"""The auger's share of a piece over the risk budget (issue 29): its top, as deep as fits."""

from __future__ import annotations

import pytest

from rex_bt.knowledge.risk import GRID_STEP_M, Look, StrikeRisk
from rex_bt.knowledge.risk_split import MIN_SLAB_M, chance, top_within_budget
from rex_bt.world.geometry import Cuboid
from rex_bt.world.scenario import DEFAULT_SENSORS

SITE = Cuboid((0.0, 0.0, -1.524), (1.524, 1.524, 0.0))
LAYER = Cuboid((0.0, 0.6, -0.8), (1.524, 0.9, -0.2))  # a deep auger layer along x
LOOK = Look(Cuboid(SITE.lo, (SITE.hi[0], SITE.hi[1], 0.0)), 0.1, ("magnetometer", "radar"))


def _risk() -> StrikeRisk:
    return StrikeRisk(SITE, tuple(DEFAULT_SENSORS.values()), True, 30.0, 0.6)


def _chance(risk: StrikeRisk, box: Cuboid) -> float:
    return chance(risk.rate + risk.command_rate(box, [], [], [LOOK]))


def test_the_top_slab_is_the_deepest_that_fits() -> None:
    """The slab fits the budget and one grid step deeper would not."""
    risk = _risk()
    budget = _chance(risk, LAYER) / 2
    top = top_within_budget(risk, LAYER, [], [], [LOOK], budget)
    assert top is not None and top.hi[2] == LAYER.hi[2] and top.lo[2] > LAYER.lo[2]
    assert _chance(risk, top) <= budget
    assert _chance(risk, top.with_face(2, 0, top.lo[2] - GRID_STEP_M)) > budget


def test_no_slab_when_even_the_thinnest_is_over() -> None:
    """A budget the thinnest slab already exceeds leaves the whole piece to the air knife."""
    risk = _risk()
    thinnest = LAYER.with_face(2, 0, LAYER.hi[2] - MIN_SLAB_M)
    assert top_within_budget(risk, LAYER, [], [], [LOOK], _chance(risk, thinnest) / 2) is None


def test_the_slab_leaves_something_worth_a_command_beneath() -> None:
    """A budget the whole piece nearly fits still leaves at least the minimum to the air knife."""
    risk = _risk()
    top = top_within_budget(risk, LAYER, [], [], [LOOK], _chance(risk, LAYER) * 0.999)
    assert top is not None
    assert top.lo[2] - LAYER.lo[2] >= MIN_SLAB_M - 1e-9


def test_a_chance_is_never_negative_zero() -> None:
    """No rate gives -0.0 (it printed as '-0.0' in the campaign CSV), the ledger's neither."""
    assert str(chance(0.0)) == "0.0" and chance(-1e-18) == 0.0
    assert chance(1.0) == pytest.approx(0.6321205588)
    assert str(_risk().probability) == "0.0"
