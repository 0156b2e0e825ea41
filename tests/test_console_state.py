"""The console's state follows the events and the server binds to 127.0.0.1 only."""

from __future__ import annotations

import json
import urllib.request

import pytest

from rex_bt.console.app import ConsoleRun
from rex_bt.console.state import ConsoleState
from rex_bt.record.events import Event
from tests.safety_fixtures import paper


def test_state_follows_guard_halt_resume_and_outcome() -> None:
    """Halt, resume and outcome events set the status the page shows."""
    s = ConsoleState()
    s(Event.of(0, 0, "tree", {"tip": "Start", "ascii": "REX"}))
    assert s.snapshot()["status"] == "running"
    s(Event.of(1, 1, "halt", {"reason": "operator stop: x"}))
    assert s.snapshot()["status"] == "halted"
    s(Event.of(2, 2, "resume", {"reason": "r"}))
    s(Event.of(3, 3, "outcome", {"outcome": "exposed", "reason": "done"}))
    assert s.snapshot()["status"] == "exposed"
    assert s.snapshot()["decide"] == ""


@pytest.mark.parametrize(("outcome", "words"), [("ambiguous", "A person must decide"),
                                                 ("struck", "a person must inspect")])
def test_an_outcome_left_to_a_person_says_so(outcome: str, words: str) -> None:
    """An ambiguous or struck run tells the operator that the next move is theirs."""
    s = ConsoleState()
    s(Event.of(3, 3, "outcome", {"outcome": outcome, "reason": "two lines match"}))
    snap = s.snapshot()
    assert snap["status"] == outcome and words in snap["decide"]


def test_console_serves_on_loopback_and_stops() -> None:
    """Without a view the console still serves its JSON on 127.0.0.1 and stops cleanly."""
    run = ConsoleRun(paper(), speed=1e6)
    port = run.start(0)
    try:
        assert run._server is not None
        sock = next(iter(run._server._sockets.values()))
        assert sock.getsockname()[0] == "127.0.0.1"
        with urllib.request.urlopen(f"http://127.0.0.1:{port}/api/state?token={run.token}") as resp:
            assert "status" in json.load(resp)
    finally:
        run.stop()
    assert all(not t.is_alive() for t in run._threads)
