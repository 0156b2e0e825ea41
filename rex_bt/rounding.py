"""Python's `round(x, ndigits)` over a whole array at once, to the same float every time.

Recording a motion rounds every joint sample (`machine.timed_motion`): one `round` call per
value was most of the recording's cost. numpy's own `np.round` scales, rounds and divides,
which is not always the float Python's `round` gives (Python rounds the exact binary value to
a decimal, half to even), so it would change the recorded motions.

Why the result is the same float: Python's `round(x, n)` is the double nearest to R / 10**n,
where R is x * 10**n, exactly, rounded to an integer (half to even). Here y = x * 10**n in
floating point is within half an ulp of that exact product, so `rint(y)` is R unless the exact
product lies within half an ulp of a half-integer; and R / 10**n divides two exact doubles, so
IEEE division gives that nearest double. The values near a half-integer (and the huge or
non-finite ones) are handed to Python's `round` itself.
"""

from __future__ import annotations

import numpy as np

MAX_DIGITS = 15  # 10**n is an exact double well beyond this; more digits than a double holds
_SURE_BELOW = 2.0**51  # |y| from here on: ulps of 1/2 or more, so always Python's round
_ULP_SLACK = 2.0**-51  # 4x the relative half-ulp bound 2**-53, for the margin to the tie


def round_like_python(values: np.ndarray, ndigits: int) -> np.ndarray:
    """`round(v, ndigits)` for every value, as floats of the same shape (a new array).

    Args:
        values: float64 values, any shape.
        ndigits: decimal digits kept after the point, 0 to `MAX_DIGITS`.

    Returns:
        Each value rounded exactly as Python's `round(float(v), ndigits)` rounds it.

    Raises:
        ValueError: `ndigits` outside 0 to `MAX_DIGITS`.
    """
    if not 0 <= ndigits <= MAX_DIGITS:
        raise ValueError(f"ndigits must be 0 to {MAX_DIGITS}, got {ndigits}")
    x = np.asarray(values, dtype=float)
    if not np.isfinite(x).all():
        return _by_python(x, ndigits)
    scale = float(10**ndigits)
    y = x * scale
    nearest = np.rint(y)
    out = nearest / scale
    size = np.abs(y)
    # |y - nearest| is exact (Sterbenz), so this is y's true distance to a half-integer
    unsure = (size >= _SURE_BELOW) | (np.abs(np.abs(y - nearest) - 0.5) <= size * _ULP_SLACK)
    if unsure.any():
        out[unsure] = [round(v, ndigits) for v in x[unsure].tolist()]
    return out


def _by_python(x: np.ndarray, ndigits: int) -> np.ndarray:
    """Every value through Python's `round` (the slow way, for non-finite input)."""
    flat = [round(v, ndigits) for v in x.ravel().tolist()]
    return np.array(flat, dtype=float).reshape(x.shape)


ROUND_IN_NUMPY_FROM = 16  # values: from here `round_like_python` is quicker than round() each


def rounded(values: list[float], ndigits: int) -> tuple[float, ...]:
    """Each value as round(v, ndigits) gives it: `round_like_python` for many, else round().

    Args:
        values: the floats.
        ndigits: decimal digits kept, 0 to `MAX_DIGITS`.

    Returns:
        The rounded floats, in order.
    """
    if len(values) >= ROUND_IN_NUMPY_FROM:
        return tuple(round_like_python(np.array(values, dtype=float), ndigits).tolist())
    return tuple([round(v, ndigits) for v in values])


def rounded_rows(rows: list[list[float]], ndigits: int) -> tuple[tuple[float, ...], ...]:
    """`rounded` of each row (a motion's samples: most have two, where round() is quicker).

    Args:
        rows: rows of floats, all of one length.
        ndigits: decimal digits kept, 0 to `MAX_DIGITS`.

    Returns:
        The rounded rows, as tuples.
    """
    if rows and len(rows) * len(rows[0]) >= ROUND_IN_NUMPY_FROM:
        out = round_like_python(np.array(rows, dtype=float), ndigits).tolist()
        return tuple(map(tuple, out))
    return tuple([tuple([round(v, ndigits) for v in row]) for row in rows])
