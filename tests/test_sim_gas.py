"""The gas reading: nothing before a strike, the peak at it, decaying by e per GAS_DECAY_S after."""

from __future__ import annotations

import math

import pytest

from rex_bt.sim.metrics import GAS_DECAY_S, GAS_PEAK_PPM, GasModel


def test_a_late_strike_reads_its_peak_then_decays_from_its_own_time() -> None:
    """A strike at 600 s reads 0 before, the peak at 600 s and peak/e one decay time later."""
    gas = GasModel()
    gas.strike(600.0)
    assert gas.ppm(599.0) == 0.0
    assert gas.ppm(600.0) == pytest.approx(GAS_PEAK_PPM, rel=1e-12)
    assert gas.ppm(600.0 + GAS_DECAY_S) == pytest.approx(GAS_PEAK_PPM / math.e, rel=1e-12)


def test_two_strikes_add_their_plumes() -> None:
    """Two strikes read the sum of their own decayed peaks."""
    gas = GasModel()
    gas.strike(100.0, 2000.0)
    gas.strike(400.0, 3000.0)
    expected = 2000.0 * math.exp(-400.0 / GAS_DECAY_S) + 3000.0 * math.exp(-100.0 / GAS_DECAY_S)
    assert gas.ppm(500.0) == pytest.approx(expected, rel=1e-12)
