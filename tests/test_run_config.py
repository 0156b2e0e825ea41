"""`RunConfig`: frozen, and the strategy is checked there once, with the CLI's message."""

from __future__ import annotations

import dataclasses
from types import SimpleNamespace

import pytest

from rex_bt.errors import RexError
from rex_bt.record.bounds import MAX_TICK_S
from rex_bt.run.config import STRATEGY_NAMES, RunConfig, check_strategy


def test_defaults_are_the_paper_run() -> None:
    """Default: volume control, the shipped paper1985 rulebook, seed 0, guards on, 5 s ticks."""
    config = RunConfig()
    assert (config.strategy, config.rules, config.seed, config.guards) == ("volume", None, 0, True)
    assert config.max_tick_s == MAX_TICK_S == 5.0 and STRATEGY_NAMES == ("element", "sequence",
                                                                          "volume")
    with pytest.raises(dataclasses.FrozenInstanceError):
        config.seed = 1  # type: ignore[misc]


def test_an_unknown_strategy_is_one_line() -> None:
    """The one check names the valid strategies (the message `rex run --strategy` prints)."""
    says = "unknown strategy 'shovel': expected one of element, sequence, volume"
    with pytest.raises(RexError, match=says):
        RunConfig(strategy="shovel")
    with pytest.raises(RexError, match=says):
        check_strategy("shovel")


def test_a_resumed_run_keeps_its_strategy_and_seed() -> None:
    """`resuming` takes them from the saved run; another strategy or seed is refused."""
    saved = SimpleNamespace(strategy="element", seed=3)
    config = RunConfig.resuming(saved, "s.state")  # type: ignore[arg-type]
    assert (config.strategy, config.seed, config.state_path) == ("element", 3, "s.state")
    with pytest.raises(RexError, match="keeps its strategy and seed"):
        RunConfig(resume=saved)  # type: ignore[arg-type]


@pytest.mark.parametrize("budget_s", [0.0, -5.0, float("nan"), float("inf"), 5.5])
def test_a_tick_budget_that_would_spin_or_skip_guards_is_refused(budget_s: float) -> None:
    """max_tick_s must be above 0 (0, -5 and NaN spin to the tick limit) and at most 5 s."""
    with pytest.raises(RexError, match="max_tick_s: expected a finite number above 0"):
        RunConfig(max_tick_s=budget_s)
