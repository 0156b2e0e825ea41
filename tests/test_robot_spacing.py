"""even_steps is np.linspace for float ends, bit for bit."""

from __future__ import annotations

import itertools

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from robot.spacing import even_floats, even_steps

ENDS = st.floats(min_value=-1e6, max_value=1e6, allow_nan=False, allow_infinity=False)


@given(ENDS, ENDS, st.integers(min_value=0, max_value=3000))
def test_even_steps_is_linspace_bit_for_bit(start: float, stop: float, num: int) -> None:
    """Same dtype, shape and bytes as np.linspace(start, stop, num), ends equal included."""
    want = np.linspace(start, stop, num)
    got = even_steps(start, stop, num)
    assert got.dtype == want.dtype and got.shape == want.shape
    assert got.tobytes() == want.tobytes()


@given(ENDS, st.integers(min_value=2, max_value=50))
def test_equal_ends_give_equal_steps(value: float, num: int) -> None:
    """A zero span (linspace's other branch) gives the end num times, bit for bit."""
    assert even_steps(value, value, num).tobytes() == np.linspace(value, value, num).tobytes()


def test_numpy_float_ends_are_taken_as_linspace_takes_them() -> None:
    """Ends that are numpy scalars (a coarse grid's entries) give linspace's bytes too."""
    edges = np.linspace(0.0, 7.3, 12)
    for a, b in itertools.pairwise(edges):
        assert even_steps(a, b, 5).tobytes() == np.linspace(a, b, 5).tobytes()


@given(ENDS, ENDS, st.integers(min_value=2, max_value=300))
def test_even_floats_is_linspace_bit_for_bit(start: float, stop: float, num: int) -> None:
    """even_floats gives np.linspace(start, stop, num)'s doubles, as a list, for num >= 2."""
    assert np.array(even_floats(start, stop, num)).tobytes() == \
        np.linspace(start, stop, num).tobytes()
    assert np.array(even_floats(start, start, num)).tobytes() == \
        np.linspace(start, start, num).tobytes()
