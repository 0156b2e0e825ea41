"""Evenly spaced samples, bit for bit as np.linspace gives them, without its argument handling.

Planning asks for small linspaces thousands of times a run (leg samples, limit-check times,
recorded motions), where numpy's argument conversion costs more than the arithmetic.
"""

from __future__ import annotations

import numpy as np


def even_steps(start: float, stop: float, num: int) -> np.ndarray:
    """np.linspace(start, stop, num) for float ends, bit for bit.

    As linspace: arange(num) times (stop - start) / (num - 1), plus start, the last set to stop
    (and where that step is zero, arange / (num - 1) * (stop - start) instead).

    Args:
        start: the first value.
        stop: the last value.
        num: how many values.

    Returns:
        The values, shape (num,).
    """
    if num < 2:
        return np.linspace(start, stop, num)
    div = num - 1
    delta = float(stop) - float(start)
    step = delta / div
    out = np.arange(num, dtype=float)
    if step == 0.0:
        out /= div
        out *= delta
    else:
        out *= step
    out += start
    out[-1] = stop
    return out


def even_floats(start: float, stop: float, num: int) -> list[float]:
    """even_steps(start, stop, num) as a list of floats, bit for bit, for num >= 2.

    The same operations on the same doubles (k times the step, plus start; the last is stop),
    without an array: a blend's samples need a few of these per coarse interval.

    Args:
        start: the first value.
        stop: the last value.
        num: how many values, 2 or more.

    Returns:
        The values as Python floats.
    """
    div = num - 1
    delta = float(stop) - float(start)
    step = delta / div
    if step == 0.0:
        out = [k / div * delta + start for k in range(num)]
    else:
        out = [k * step + start for k in range(num)]
    out[-1] = stop
    return out
