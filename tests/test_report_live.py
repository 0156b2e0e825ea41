"""Output as it happens: each step printed when it is decided, a status line on a terminal."""

from __future__ import annotations

import io

from rex_bt.record.event_kinds import GuardEvent, StepEvent, TickEvent
from rex_bt.record.events import Event
from rex_bt.report.listing import listing_head
from rex_bt.report.live import LiveListing, StatusLine

HEAD = listing_head("w.yaml", "volume", "paper1985", 0)


def _step(n: int, t_s: float, activity: str = "scan", region: str = "top surface") -> Event:
    return Event(t_s, n, StepEvent(n, activity, region, "perform a scan", "scan_plan::site",
                                   None, None))


def test_each_step_is_printed_as_its_event_arrives() -> None:
    """The head at once; step 1's lines right after its event, before step 2 exists."""
    out = io.StringIO()
    listing = LiveListing(out, HEAD)
    assert out.getvalue() == HEAD + "\n\n"
    listing(_step(1, 0.0))
    assert out.getvalue().endswith(" 1. Scan - top surface  [t 0:00:00, rule scan_plan::site]\n"
                                   "    perform a scan\n")
    listing(_step(2, 130.0))
    assert " 2. Scan - top surface  [t 0:02:10" in out.getvalue()


def test_a_pause_is_printed_when_it_ends() -> None:
    """A person-in-zone pause is a listing line once the guard clears (with both times)."""
    out = io.StringIO()
    listing = LiveListing(out, HEAD)
    listing(Event(120.0, 5, GuardEvent("Danger zone clear", "paused", "a person")))
    assert "paused" not in out.getvalue()
    listing(Event(180.0, 9, GuardEvent("Danger zone clear", "ok", "")))
    assert out.getvalue().endswith("    paused 0:02:00-0:03:00 by Danger zone clear: a person\n")


def test_no_steps_says_so_at_the_end() -> None:
    """A run that decided nothing ends its streamed listing with `(no steps)`, as the report."""
    out = io.StringIO()
    listing = LiveListing(out, HEAD)
    listing.finish()
    assert out.getvalue() == HEAD + "\n\n(no steps)\n"


def test_status_line_shows_clock_tick_and_activity_and_is_wiped() -> None:
    """The status is redrawn in place (carriage return) and wiped before other output."""
    err = io.StringIO()
    status = StatusLine(err)
    status(_step(4, 136.0, "primary", "top slice"))
    status(Event(671.0, 136, TickEvent("RUNNING", "Operate primary", 3, 4, 0)))
    text = err.getvalue()
    assert text.startswith("\rrex run: sim 0:11:11  tick 136  Primary Excavation - top slice  "
                           "(Operate primary)")
    status.clear()
    assert err.getvalue().endswith("\r\x1b[K") and "\n" not in err.getvalue()


def test_heartbeat_says_a_line_every_few_seconds_and_not_before() -> None:
    """A tick 1 s after the last line says nothing; one 3 s after says clock, tick, activity."""
    from rex_bt.report.heartbeat import Heartbeat

    now = [0.0]
    err = io.StringIO()
    beat = Heartbeat(err, "rex compare: volume (3/3)", every_s=3.0, clock=lambda: now[0],
                     first="running")
    beat(_step(3, 0.0))
    assert err.getvalue() == ""  # nothing before the run's first tick
    now[0] = 1.0
    beat(Event(60.0, 10, TickEvent("RUNNING", "Operate scan", 1, 1, 0)))
    assert err.getvalue() == "rex compare: volume (3/3): running\n"
    now[0] = 3.5
    beat(Event(720.0, 90, TickEvent("RUNNING", "Operate scan", 1, 1, 0)))
    assert err.getvalue().splitlines()[-1] == (
        "rex compare: volume (3/3): sim 0:12:00, tick 90, Scan - top surface")
