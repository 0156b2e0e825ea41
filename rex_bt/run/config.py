"""`RunConfig`: how one run is made (everything but the world and the listeners), checked once."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from rex_bt.errors import RexError
from rex_bt.record.bounds import MAX_SEED, MAX_TICK_S, MAX_TICKS
from rex_bt.strategies import STRATEGIES

if TYPE_CHECKING:
    from collections.abc import Callable

    from rex_bt.interface import MonitoredGround
    from rex_bt.knowledge.rulebook import Rulebook
    from rex_bt.run.saved import SavedRun
    from rex_bt.world.scenario_types import Scenario

STRATEGY_NAMES = tuple(STRATEGIES)
DEFAULT_STRATEGY = "volume"


def check_seed(seed: object, where: str = "seed") -> int:
    """Return the seed, or raise a one-line RexError: a whole number from 0 to MAX_SEED.

    Args:
        seed: the value to check.
        where: what to name in the message.

    Returns:
        The seed.

    Raises:
        RexError: not a whole number from 0 to MAX_SEED.
    """
    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed <= MAX_SEED:
        raise RexError(f"{where}: expected a seed, a whole number from 0 to {MAX_SEED}, "
                       f"found {seed!r}")
    return seed


def check_strategy(name: str) -> str:
    """Return the strategy name, or raise a one-line RexError naming the valid ones.

    Args:
        name: a strategy's name.

    Returns:
        The name.

    Raises:
        RexError: not one of STRATEGIES (the message lists them).
    """
    if name not in STRATEGIES:
        raise RexError(f"unknown strategy {name!r}: expected one of {', '.join(STRATEGIES)}")
    return name


def check_tick_budget(max_tick_s: float, where: str = "max_tick_s") -> float:
    """Return the tick budget [s], or raise a one-line RexError: above 0, at most MAX_TICK_S.

    0, a negative or a NaN budget spends nothing a tick, and the run spins to its tick limit.

    Args:
        max_tick_s: the budget [s].
        where: what to name in the message.

    Returns:
        The budget [s].

    Raises:
        RexError: not a finite number above 0 and at most MAX_TICK_S.
    """
    if not (isinstance(max_tick_s, int | float) and 0.0 < max_tick_s <= MAX_TICK_S):
        raise RexError(f"{where}: expected a finite number above 0 and at most {MAX_TICK_S:g} s, "
                       f"found {max_tick_s!r}")
    return max_tick_s


@dataclass(frozen=True)
class RunConfig:
    """What a run is made with; the listeners and the operator are handed to the runner apart.

    Attributes:
        strategy: element | sequence | volume control (checked here, once).
        rules: a shipped rulebook's name, a rulebook file, or a parsed `Rulebook` (what a
            campaign's worker is handed, so the file need not exist there); None is `paper1985`.
        seed: the sensor-noise seed.
        max_ticks: ticks without an outcome before the run ends `halted`.
        max_tick_s: the most simulated time one tick may spend [s], so a guard acts promptly.
        guards: with the safety guards (operator stop, gas, tool health, danger zone).
        state_path: where a halt saves the run (None: not saved).
        resume: a saved, halted run to carry on (its strategy and seed must be these).
        ground: the ground factory, `(scenario, seed) -> MonitoredGround`; None is the
            simulator (`rex_bt.run.build.simulated_ground`).
        strict: let a bug (not a REX error) in a leaf propagate instead of halting the run;
            None reads the REX_STRICT environment variable.
    """

    strategy: str = DEFAULT_STRATEGY
    rules: str | Path | Rulebook | None = None
    seed: int = 0
    max_ticks: int = MAX_TICKS
    max_tick_s: float = MAX_TICK_S
    guards: bool = True
    state_path: str | Path | None = None
    resume: SavedRun | None = None
    strict: bool | None = None
    ground: Callable[[Scenario, int], MonitoredGround] | None = None

    def __post_init__(self) -> None:
        check_strategy(self.strategy)
        check_tick_budget(self.max_tick_s)
        if self.resume is not None and (self.resume.strategy, self.resume.seed) != (
                self.strategy, self.seed):
            raise RexError(f"a resumed run keeps its strategy and seed "
                           f"({self.resume.strategy}, seed {self.resume.seed}); "
                           f"found {self.strategy}, seed {self.seed}")

    @classmethod
    def resuming(cls, saved: SavedRun, state_path: str | Path | None = None) -> RunConfig:
        """The configuration that carries `saved` on: its strategy and seed.

        Args:
            saved: the halted run to carry on.
            state_path: where a further halt saves it (None: not saved).

        Returns:
            A `RunConfig` with the saved run's strategy and seed.
        """
        return cls(strategy=saved.strategy, seed=saved.seed, state_path=state_path,
                   resume=saved)
