"""Tests for rex_bt.rounding: Python's round over arrays, to the same float."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rex_bt.rounding import round_like_python


def _same(got: list[float], want: list[float]) -> bool:
    return all((g == w or (math.isnan(g) and math.isnan(w)))
               and math.copysign(1.0, g) == math.copysign(1.0, w)
               for g, w in zip(got, want, strict=True))


@pytest.mark.parametrize("ndigits", [0, 4, 5, 9])
def test_random_values_round_as_python_rounds_them(ndigits: int) -> None:
    """Values of every magnitude a motion records round to the very float `round` gives."""
    rng = np.random.default_rng(ndigits)
    x = rng.uniform(-10.0, 10.0, 20000) * 10.0 ** rng.integers(-7, 5, 20000)
    assert _same(round_like_python(x, ndigits).tolist(), [round(v, ndigits) for v in x.tolist()])


@pytest.mark.parametrize("ndigits", [4, 5])
def test_values_next_to_a_decimal_tie_round_as_python_rounds_them(ndigits: int) -> None:
    """A few ulps either side of a half-way decimal, where numpy's np.round goes wrong, agree."""
    rng = np.random.default_rng(7)
    ties = (rng.integers(-10**6, 10**6, 4000) + 0.5) / 10.0**ndigits
    x = ties + np.spacing(ties) * rng.integers(-3, 4, ties.size)
    want = [round(v, ndigits) for v in x.tolist()]
    assert np.round(x, ndigits).tolist() != want  # the shortcut this module must not take
    assert _same(round_like_python(x, ndigits).tolist(), want)


def test_signs_exact_ties_and_non_finite_values_as_python() -> None:
    """Negative zeros, exact binary ties (half to even), inf and nan come out as `round`'s."""
    x = np.array([0.0, -0.0, -1e-9, 1 / 64, -1 / 64, 2.5e-5, 0.125, math.inf, -math.inf, math.nan])
    assert _same(round_like_python(x, 5).tolist(), [round(v, 5) for v in x.tolist()])


def test_shape_is_kept() -> None:
    """A (samples, joints) array comes back in its shape, each row rounded."""
    x = np.arange(12.0).reshape(3, 4) / 7.0
    got = round_like_python(x, 5)
    assert got.shape == (3, 4)
    assert got.tolist() == [[round(v, 5) for v in row] for row in x.tolist()]


def test_digits_outside_the_range_are_refused() -> None:
    """More digits than a double holds (or negative ones) are a ValueError, not a wrong float."""
    with pytest.raises(ValueError, match="ndigits"):
        round_like_python(np.zeros(2), 16)
