"""The JSON-lines log: written tick by tick, read back, truncated, and replayed into a result."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from test_report import paper_result

from rex_bt.record.event_kinds import (
    BlackboardEvent,
    CommandEvent,
    OutcomeEvent,
    ReportEvent,
    StepEvent,
    ToolChangeEvent,
    TreeEvent,
    WorldModelEvent,
)
from rex_bt.record.events import Event, EventBus
from rex_bt.record.log import LogError, LogWriter, make_header, read_log
from rex_bt.record.results import RunResult
from rex_bt.report import format_report, result_from_events, result_from_log, site_of_log
from rex_bt.world.geometry import Cuboid

SITE = {"length_x_m": 1.524, "width_y_m": 1.524, "depth_m": 1.524}
BOX = Cuboid((0.0, 0.0, -0.5), (0.5, 0.5, 0.0))


def header() -> dict[str, object]:
    """Build the header of a paper-example run."""
    return make_header("worlds/paper_example.yaml", "volume", "paper1985", 0, site=SITE)


def emit_paper_run(bus: EventBus, result: RunResult) -> None:
    """Emit events like a run of the paper's example: steps, talk, soil, an extension."""
    for step in result.steps:
        bus.tick += 1
        bus.t_s = step.t_s
        bus.publish(TreeEvent(f"{step.activity} plan", "[o] root"))
        bus.publish(StepEvent(step.n, step.activity, step.region, step.reason, step.rule,
                              None, None))
        if step.activity in ("scan", "primary", "secondary"):
            bus.publish(CommandEvent(step.activity, "down", BOX, 1, 30.0))
            bus.t_s += 30.0
            if step.activity == "scan":
                bus.publish(ReportEvent("scan", (), detections=0))
            else:
                bus.publish(ReportEvent("work", (), removed_m3=0.1, contacts=0, strikes=0,
                                        halted=False))
        if step.n == 3:
            bus.publish(WorldModelEvent("object_extended", "obstruction", role="obstruction",
                                        status="extended", bounds=BOX, uncertainty_m=0.05))
            bus.publish(BlackboardEvent("q", np.array([0.5, 1.0]), "test"))
        if step.n == 9:
            bus.publish(ToolChangeEvent("primary", "secondary", 60.0))
    bus.publish(OutcomeEvent(result.outcome, result.reason))


def write_log(path: Path, *, finish: bool = True) -> RunResult:
    """Write a whole paper-like run's log to `path`; return its result."""
    result = paper_result()
    writer = LogWriter(path, header())
    bus = EventBus()
    bus.subscribe(writer)
    emit_paper_run(bus, result)
    writer.close(result if finish else None)
    return result


def test_one_line_per_tick_between_header_and_footer(tmp_path: Path) -> None:
    """The log is a header, one line per tick with that tick's events, then the result."""
    path = tmp_path / "run.jsonl"
    write_log(path)
    lines = [json.loads(line) for line in path.read_text().splitlines()]
    assert [d["type"] for d in (lines[0], lines[-1])] == ["header", "result"]
    assert lines[0]["world"] == "worlds/paper_example.yaml" and lines[0]["version"]
    ticks = lines[1:-1]
    assert [d["tick"] for d in ticks] == list(range(1, 14))
    assert [e["kind"] for e in ticks[2]["events"]] == [
        "tree", "step", "command", "report", "world_model", "blackboard"]
    assert ticks[2]["events"][5]["data"]["value"] == [0.5, 1.0]  # numpy made plain


def test_lines_are_flushed_as_ticks_end(tmp_path: Path) -> None:
    """A tick's line is on disk as soon as the next tick begins, before the writer is closed."""
    path = tmp_path / "run.jsonl"
    writer = LogWriter(path, header())
    writer(Event(0.0, 1, TreeEvent("Start", "REX")))
    assert len(path.read_text().splitlines()) == 1  # only the header: tick 1 may still grow
    writer(Event(5.0, 2, TreeEvent("Preplan", "REX")))
    assert json.loads(path.read_text().splitlines()[1])["tick"] == 1
    writer.close()
    writer.close()  # idempotent
    assert len(path.read_text().splitlines()) == 3


def test_read_back_events(tmp_path: Path) -> None:
    """Reading a log gives back every event with its tick, time, kind and payload."""
    path = tmp_path / "run.jsonl"
    result = write_log(path)
    log = read_log(path)
    assert not log.truncated and log.result == result.as_json()
    report = next(e for e in log.events if e.kind == "report")
    assert report.tick == 3 and report.t_s == 270.0
    assert report.payload == ReportEvent("scan", (), detections=0)


def test_payload_kind_key_survives(tmp_path: Path) -> None:
    """A payload with its own `kind` key does not clobber the event's kind in the log."""
    path = tmp_path / "run.jsonl"
    with LogWriter(path, header()) as writer:
        writer(Event(1.0, 1, ReportEvent("scan", ("sonar",), detections=2)))
    (event,) = read_log(path).events
    assert (event.kind, event.data) == ("report", {"kind": "scan", "faults": ["sonar"],
                                                   "detections": 2})


def test_replay_reproduces_the_report(tmp_path: Path) -> None:
    """The report rebuilt from the log is the report of the run, word for word."""
    path = tmp_path / "run.jsonl"
    result = write_log(path)
    assert result_from_log(path) == result
    assert format_report(result_from_log(path)) == format_report(result)


def test_truncated_log_reads_to_last_complete_line(tmp_path: Path) -> None:
    """A log cut mid-line (a killed run) reads up to its last complete line, flagged truncated."""
    path = tmp_path / "run.jsonl"
    write_log(path, finish=False)
    whole = path.read_bytes()
    cut = whole[: whole.rindex(b"\n", 0, len(whole) - 1) + 25]  # 25 bytes into the last line
    path.write_bytes(cut)
    log = read_log(path)
    assert log.truncated and log.result is None
    assert [t.tick for t in log.ticks] == list(range(1, 13))


def test_events_alone_rebuild_steps_and_talk(tmp_path: Path) -> None:
    """Without a result line, the steps and the counted figures come from the events."""
    path = tmp_path / "run.jsonl"
    result = write_log(path, finish=False)
    log = read_log(path)
    rebuilt = result_from_events(log.events, log.header)
    assert rebuilt.steps == result.steps
    assert rebuilt.outcome == "exposed"
    s = rebuilt.stats
    assert (s.passed, s.extensions, s.tool_changes, s.ticks) == (20, 1, 1, 14)  # ticks from 0
    assert s.excavated_pct == pytest.approx(100 * 0.8 / 1.524**3)
    assert s.primary_pct == pytest.approx(50.0)
    assert result_from_log(path) == rebuilt
    assert site_of_log(log) is not None


def test_unfinished_run_without_outcome_reads_as_halted(tmp_path: Path) -> None:
    """A log that stops before any outcome replays as halted, saying where it ends."""
    path = tmp_path / "run.jsonl"
    with LogWriter(path, header()) as writer:
        writer(Event(0.0, 1, StepEvent(1, "start", "", "hi", "start", None, None)))
    result = result_from_log(path)
    assert result.outcome == "halted"
    assert result.reason == "the log ends at tick 1 without a result (the run did not finish)"


def test_not_a_log(tmp_path: Path) -> None:
    """A file that is not a REX log, or is missing, is one clear error."""
    path = tmp_path / "x.jsonl"
    path.write_text('{"hello": 1}\n')
    with pytest.raises(LogError, match="not a REX log"):
        read_log(path)
    with pytest.raises(LogError, match="cannot read the log"):
        read_log(tmp_path / "missing.jsonl")
    with pytest.raises(LogError, match="cannot write the log"):
        LogWriter(tmp_path / "no" / "such" / "dir.jsonl", header())
