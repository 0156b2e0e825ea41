"""Events as Foxglove Log lines: the level says how much the event matters."""

from __future__ import annotations

import pytest

from rex_bt.record.event_kinds import (
    ExceptionEvent,
    GuardEvent,
    HaltEvent,
    OutcomeEvent,
    ReportEvent,
    StepEvent,
)
from rex_bt.record.events import Event
from rex_bt.viz.mcap_log import level_of, log_of
from rex_bt.viz.mcap_scene import stamp

FATAL, ERROR, WARNING, INFO, DEBUG = 5, 4, 3, 2, 1


@pytest.mark.parametrize(("payload", "level"), [
    (StepEvent(3, "scan", "site", "no target yet", "scan::again", None, None), INFO),
    (GuardEvent("Gas below alarm", "ok", ""), INFO),
    (GuardEvent("Danger zone clear", "paused", "person in zone"), WARNING),
    (GuardEvent("Gas below alarm", "halted", "gas 900 ppm"), ERROR),
    (HaltEvent("operator stop"), ERROR),
    (ReportEvent("work", (), removed_m3=0.1, contacts=1, strikes=1), ERROR),
    (ReportEvent("work", ("primary_fault",), removed_m3=0.0, contacts=0, strikes=0), WARNING),
    (ReportEvent("scan", (), detections=2), DEBUG),
    (OutcomeEvent("exposed", "done"), INFO),
    (OutcomeEvent("unreachable", "no way in"), WARNING),
    (OutcomeEvent("halted", "stopped"), ERROR),
    (ExceptionEvent("KeyError", "x", "Traceback ..."), FATAL),
])
def test_each_event_gets_the_level_its_meaning_has(payload: object, level: int) -> None:
    """Strikes, halts and halting guards are errors, faults and pauses warnings, a bug fatal."""
    event = Event(12.5, 3, payload)  # type: ignore[arg-type]
    assert level_of(event).value == level
    assert f"rex.{event.kind}".encode() in log_of(event).encode()  # protobuf: the name
    stamped = stamp(event.t_s)
    assert (stamped.sec, stamped.nsec) == (12, 500_000_000)
