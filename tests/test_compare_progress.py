"""`rex compare` reports progress on stderr, terminal or not; `--quiet` keeps stderr empty."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import pytest
from test_report import paper_result

import rex_bt.run.runner as runner
from rex_bt.cli import main
from rex_bt.record.event_kinds import TickEvent
from rex_bt.record.events import Event, Listener
from rex_bt.record.results import RunResult
from rex_bt.run.config import RunConfig


def _scripted(scenario: Any, config: RunConfig, *, listeners: Sequence[Listener] = (),
              **_: Any) -> RunResult:
    """The paper's run for the strategy, after one tick told to the listeners."""
    for listener in listeners:
        listener(Event(10.0, 1, TickEvent("RUNNING", "Operate scan", 1, 1, 0)))
    return paper_result(config.strategy)


def test_compare_says_each_strategy_on_stderr_and_quiet_does_not(
        capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch) -> None:
    """Off a terminal each strategy has a `running` and a `done` line; --quiet prints none."""
    monkeypatch.setattr(runner, "run_scenario", _scripted)
    assert main(["compare"]) == 0
    out, err = capsys.readouterr()
    for k, name in enumerate(("element", "sequence", "volume"), start=1):
        assert f"rex compare: {name} ({k}/3): running\n" in err
        assert f"rex compare: {name} ({k}/3): done: exposed, sim " in err
    assert main(["compare", "--quiet"]) == 0
    quiet_out, quiet_err = capsys.readouterr()
    assert (quiet_out, quiet_err) == (out, "")
