"""A run's bounds: how long it may go on, how far one tick may move the clock, its seed's range."""

from __future__ import annotations

from typing import Final

MAX_TICKS: Final = 200_000  # a run with no outcome after this many ticks ends halted
MAX_TICK_S: Final = 5.0  # a tick never advances the simulated clock by more than this [s]
MAX_SEED: Final = 2**32 - 1  # numpy's default_rng takes 0 .. 2^32-1 here
