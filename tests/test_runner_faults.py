"""A machine fault inside a leaf halts the run with the reason; a bug propagates when strict."""

from __future__ import annotations

from pathlib import Path

import pytest

from rex_bt.machine import Machine
from rex_bt.record.log import LogWriter, make_header, read_log
from rex_bt.run.config import RunConfig
from rex_bt.run.runner import run_world
from robot.errors import RobotError

WORLDS = Path(__file__).resolve().parent.parent / "worlds"


def _fail_third_prepare(monkeypatch: pytest.MonkeyPatch, err: Exception) -> None:
    """Make the machine's third `prepare` raise `err`."""
    calls = {"n": 0}
    real = Machine.prepare

    def failing(self, *args, **kwargs):  # type: ignore[no-untyped-def]
        calls["n"] += 1
        if calls["n"] == 3:
            raise err
        return real(self, *args, **kwargs)

    monkeypatch.setattr(Machine, "prepare", failing)


def test_a_leaf_that_raises_halts_the_run_and_keeps_the_log(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """The machine failing mid-run ends `halted` with the fault named, the events kept."""
    _fail_third_prepare(monkeypatch, RobotError("hydraulic pressure lost"))
    events = []
    result = run_world(WORLDS / "paper_example.yaml", RunConfig(strict=True),
                       listeners=[events.append])
    assert result.outcome == "halted"
    assert result.reason == "fault in Operate scan: RobotError: hydraulic pressure lost"
    assert [e.kind for e in events][-1] == "outcome"
    assert any(e.kind == "world_model" and e.data["change"] == "object_added"
               and e.data["name"] == "found_1" for e in events)


def test_a_bug_in_a_leaf_propagates_when_strict(monkeypatch: pytest.MonkeyPatch) -> None:
    """An exception that is not the project's own is not turned into a `halted` run (tests)."""
    _fail_third_prepare(monkeypatch, ZeroDivisionError("a bug"))
    with pytest.raises(ZeroDivisionError, match="a bug"):
        run_world(WORLDS / "paper_example.yaml")  # strict: REX_STRICT=1 in the suite


def test_a_bug_in_a_leaf_is_a_halt_with_its_traceback_logged_otherwise(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path,
) -> None:
    """Not strict: the run ends `halted` and the log holds the bug's traceback."""
    _fail_third_prepare(monkeypatch, ZeroDivisionError("a bug"))
    path = tmp_path / "run.jsonl"
    writer = LogWriter(path, make_header("w", "volume", "paper1985", 0))
    result = run_world(WORLDS / "paper_example.yaml", RunConfig(strict=False), listeners=[writer])
    writer.close(result)
    assert result.outcome == "halted" and "ZeroDivisionError: a bug" in result.reason
    logged = [e for e in read_log(path).events if e.kind == "exception"]
    assert len(logged) == 1 and "Traceback" in logged[0].data["traceback"]
    assert "ZeroDivisionError: a bug" in logged[0].data["traceback"]


def test_a_campaign_run_that_hits_a_bug_is_an_error_row_unless_strict(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """`rex campaign`: a bug is an error row, and with --strict (REX_STRICT) it propagates."""
    import rex_bt.run.runner
    from rex_bt.campaign.execute import run_task
    from rex_bt.campaign.plan import Task
    from rex_bt.errors import STRICT_ENV

    def buggy(*args: object, **kwargs: object) -> None:
        raise ZeroDivisionError("a bug")

    monkeypatch.setattr(rex_bt.run.runner, "run_scenario", buggy)
    task = Task(str(WORLDS / "paper_example.yaml"), "volume", "paper1985", None, 0)
    with pytest.raises(ZeroDivisionError):
        run_task(task)
    monkeypatch.setenv(STRICT_ENV, "0")
    row = run_task(task)
    assert row["outcome"] == "error" and "ZeroDivisionError: a bug" in row["error"]
