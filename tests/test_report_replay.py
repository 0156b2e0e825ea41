"""`rex report` on a log without its result line says what the events cannot tell: unknown."""

from __future__ import annotations

from pathlib import Path

import pytest
from test_log import header, write_log

from rex_bt.cli import main
from rex_bt.record.event_kinds import TickEvent
from rex_bt.record.events import Event
from rex_bt.record.log import read_log
from rex_bt.report import result_from_events, result_from_log


def test_a_log_without_result_marks_the_truths_figures_unknown(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """No result line: target exposed, min clearance, ... read `unknown`, never `0.0 %`."""
    path = tmp_path / "run.jsonl"
    write_log(path, finish=False)
    assert main(["report", str(path)]) == 0
    out = capsys.readouterr().out
    for label in ("target exposed", "min clearance", "truly exposed", "strike risk",
                  "model disagreement", "clips"):
        line = next(x for x in out.splitlines() if x.strip().startswith(label))
        assert line.endswith("unknown (the log has no result line)"), line
    assert "0.0 %" not in next(x for x in out.splitlines() if "target exposed" in x)


def test_clips_come_from_the_last_tick() -> None:
    """A log's tick lines carry the running clips: the last one is the run's, and is known."""
    events = [Event(1.0, 1, TickEvent("RUNNING", "Plan", 7, 1, 0)),
              Event(2.0, 2, TickEvent("RUNNING", "Plan", 12, 2, 0))]
    result = result_from_events(events, header())
    assert result.stats.clips == 12 and "clips" not in result.unknown
    assert "target_exposed_pct" in result.unknown


def test_a_finished_log_has_no_unknowns(tmp_path: Path) -> None:
    """With its result line the log's result is the run's, nothing unknown."""
    path = tmp_path / "run.jsonl"
    write_log(path)
    assert result_from_log(path).unknown == ()
    assert read_log(path).result is not None
