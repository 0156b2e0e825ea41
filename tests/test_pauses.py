"""A guard's pauses (a person in the danger zone) are read from the events, and listed."""

from __future__ import annotations

from dataclasses import replace

from rex_bt.record.event_kinds import GuardEvent
from rex_bt.record.events import Event
from rex_bt.record.pauses import pauses_of
from rex_bt.record.results import Pause
from rex_bt.report import format_listing
from tests.test_report import paper_result

ZONE = "Danger zone clear"
PERSON = "a person is inside the danger zone"


def _guard(t_s: float, state: str, detail: str = "") -> Event:
    return Event(t_s, int(t_s), GuardEvent(ZONE, state, detail))


def test_a_pause_spans_paused_to_the_next_other_state() -> None:
    """Paused at 120 s, paused again at 130 s, ok at 180 s is one pause from 120 s to 180 s."""
    events = [_guard(0.0, "ok"), _guard(120.0, "paused", PERSON), _guard(130.0, "paused", PERSON),
              _guard(180.0, "ok")]
    assert pauses_of(events) == (Pause(ZONE, PERSON, 120.0, 180.0),)


def test_a_pause_still_on_at_the_end_has_no_end() -> None:
    """A guard paused when the events stop is a pause with end None ("to the end")."""
    assert pauses_of([_guard(5.0, "paused", PERSON)]) == (Pause(ZONE, PERSON, 5.0, None),)


def test_the_listing_shows_a_pause_under_the_step_it_interrupted() -> None:
    """A pause at 2:30 is a line right after step 2 (begun at 2:00), before step 3 (4:00)."""
    result = replace(paper_result(), pauses=(Pause(ZONE, PERSON, 150.0, 210.0),))
    lines = format_listing(result).splitlines()
    line = "    paused 0:02:30-0:03:30 by Danger zone clear: " + PERSON
    at = lines.index(line)
    assert lines[at - 2].startswith(" 2. ") and lines[at + 1].startswith(" 3. ")


def test_the_json_keeps_pauses_and_leaves_them_out_when_none() -> None:
    """A result's JSON has `pauses` only when there were some, and reads back the same."""
    from rex_bt.report import result_from_json

    assert "pauses" not in paper_result().as_json()
    result = replace(paper_result(), pauses=(Pause(ZONE, PERSON, 150.0, None),))
    doc = result.as_json()
    assert doc["pauses"] == [{"guard": ZONE, "detail": PERSON, "start_s": 150.0, "end_s": None}]
    assert result_from_json(doc).pauses == result.pauses
