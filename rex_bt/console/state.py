"""What the console page shows, fed from the run's events (a listener; it never drives the run)."""

from __future__ import annotations

import threading
from typing import Any

from rex_bt.record.event_kinds import (
    GuardEvent,
    HaltEvent,
    OutcomeEvent,
    ResumeEvent,
    StepEvent,
    TreeEvent,
    TreeShapeEvent,
    TreeStatusEvent,
)
from rex_bt.record.events import Event
from rex_bt.viz.replay_data import ReplayData
from rex_bt.viz.series import SeriesData

# outcomes that leave the next move to a person, and what the page says of each (issue 28)
DECIDE = {
    "ambiguous": "A person must decide: more than one uncovered line matches the work order's "
                 "record, and REX will not choose between them (see the reason).",
    "struck": "Work has stopped after a strike: the arm has retreated; a person must inspect "
              "the struck object before anything more is dug.",
}


class ConsoleState:
    """Thread-safe snapshot of the run for the page: tree, listing, guards, status."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self.status = "starting"  # running, halted, or the outcome
        self.tree = ""
        self.tip = ""
        self.steps: list[dict[str, Any]] = []
        self.guards: dict[str, dict[str, str]] = {}
        self.reason = ""
        self.t_s = 0.0
        self.tick = 0
        self.last_tick = 0
        self.between_ticks = False  # the run is pacing after `last_tick`, not inside a tick
        # the tick under way when Stop was pressed (its guards were already checked), or the last
        # finished one when pressed between ticks: the guards of the tick after it act on Stop
        self.stop_tick: int | None = None
        self.halt_tick: int | None = None  # the tick whose guard halted the run
        self.shape: list[dict[str, Any]] = []  # the tree's nodes, pre-order (tree_shape event)
        self.letters = ""  # their statuses now, one letter each (tree_status event)
        self.feedback: dict[str, str] = {}
        self.stats = ""  # outcome and statistics once the run has ended
        self.decide = ""  # what the outcome leaves to a person (issue 28), or ""
        # the recording's timeline marks and time series, as far as the run has got
        self._replay = ReplayData()
        self._series = SeriesData()

    def __call__(self, event: Event) -> None:
        """Take one event."""
        with self._lock:
            self.t_s, self.tick = event.t_s, event.tick
            self._replay.take(event)
            self._series.take(event)
            match event.payload:
                case TreeEvent() as tree:
                    self.tree, self.tip = tree.ascii, tree.tip
                    if self.status == "starting":
                        self.status = "running"
                case StepEvent() as step:
                    self.steps.append({"n": step.n, "activity": step.activity,
                                       "region": step.region, "reason": step.reason})
                case TreeShapeEvent(nodes=nodes):
                    self.shape = [dict(node) for node in nodes]
                case TreeStatusEvent(status=letters) as snapshot:
                    self.letters, self.feedback = letters, snapshot.feedback_by_index
                case GuardEvent() as guard:
                    self._guard(guard, event.tick)
                case HaltEvent() as halt if halt.of_run:
                    self.status, self.reason = "halted", halt.reason
                case ResumeEvent():
                    self.status, self.reason = "running", ""
                case OutcomeEvent() as outcome:
                    self.status, self.reason = str(outcome.outcome), outcome.reason
                    self.decide = DECIDE.get(self.status, "")

    def _guard(self, guard: GuardEvent, tick: int) -> None:
        self.guards[guard.guard] = {"state": guard.state, "detail": guard.detail}
        if guard.state == "halted" and guard.guard == "Operator stop":
            self.halt_tick = tick
        if guard.state == "paused" and self.status in ("running", "starting"):
            self.status, self.reason = "paused", guard.detail
        elif guard.state == "ok" and self.status == "paused":
            self.status, self.reason = "running", ""

    def ticked(self, tick: int) -> None:
        """The run finished tick `tick` (events come only on some ticks)."""
        with self._lock:
            self.last_tick, self.between_ticks = tick, True

    def tick_starts(self) -> None:
        """The run leaves its pacing: the next tick is under way."""
        with self._lock:
            self.between_ticks = False

    def finished(self, stats: str) -> None:
        """The run has ended: keep its outcome and statistics for the page."""
        with self._lock:
            self.stats = stats

    def pressed_stop(self) -> None:
        """Note the tick under way (or the last finished, between ticks) when Stop was pressed."""
        with self._lock:
            self.stop_tick = self.last_tick if self.between_ticks else self.last_tick + 1

    def snapshot(self) -> dict[str, Any]:
        """The page's JSON."""
        with self._lock:
            return {"status": self.status, "reason": self.reason, "tree": self.tree,
                    "tip": self.tip, "steps": list(self.steps), "guards": dict(self.guards),
                    "t_s": round(self.t_s, 1), "tick": self.tick, "stop_tick": self.stop_tick,
                    "halt_tick": self.halt_tick, "shape": self.shape, "letters": self.letters,
                    "feedback": dict(self.feedback), "stats": self.stats,
                    "decide": self.decide,
                    "marks": [{"t": round(m.t_s, 2), **m.data} for m in self._replay.marks],
                    "series": self._series.as_json(lambda t_s, tick: t_s)}
