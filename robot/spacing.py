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
