"""What the console page shows, fed from the run's events (a listener; it never drives the run)."""

from __future__ import annotations

import threading
from typing import Any

from rex_bt.run.events import Event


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
        self.stop_tick: int | None = None  # the tick during which Stop was pressed
        self.halt_tick: int | None = None  # the tick whose guard halted the run
        self.shape: list[dict[str, Any]] = []  # the tree's nodes, pre-order (tree_shape event)
        self.letters = ""  # their statuses now, one letter each (tree_status event)
        self.feedback: dict[str, str] = {}
        self.stats = ""  # outcome and statistics once the run has ended

    def __call__(self, event: Event) -> None:
        """Take one event."""
        with self._lock:
            self.t_s, self.tick = event.t_s, event.tick
            d = event.data
            if event.kind == "tree":
                self.tree, self.tip = d["ascii"], d["tip"]
                if self.status == "starting":
                    self.status = "running"
            elif event.kind == "step":
                self.steps.append({"n": d["n"], "activity": d["activity"],
                                   "region": d["region"], "reason": d["reason"]})
            elif event.kind == "tree_shape":
                self.shape = list(d["nodes"])
            elif event.kind == "tree_status":
                self.letters, self.feedback = str(d["status"]), dict(d["feedback"])
            elif event.kind == "guard":
                self.guards[d["guard"]] = {"state": d["state"], "detail": d.get("detail", "")}
                if d["state"] == "halted" and d["guard"] == "Operator stop":
                    self.halt_tick = event.tick
                if d["state"] == "paused" and self.status in ("running", "starting"):
                    self.status, self.reason = "paused", str(d.get("detail", ""))
                elif d["state"] == "ok" and self.status == "paused":
                    self.status, self.reason = "running", ""
            elif event.kind == "halt" and "q" not in d:
                self.status, self.reason = "halted", d["reason"]
            elif event.kind == "resume":
                self.status, self.reason = "running", ""
            elif event.kind == "outcome":
                self.status, self.reason = str(d["outcome"]), str(d["reason"])

    def ticked(self, tick: int) -> None:
        """The run finished tick `tick` (events come only on some ticks)."""
        with self._lock:
            self.last_tick = tick

    def finished(self, stats: str) -> None:
        """The run has ended: keep its outcome and statistics for the page."""
        with self._lock:
            self.stats = stats

    def pressed_stop(self) -> None:
        """Note the last tick finished when Stop was pressed."""
        with self._lock:
            self.stop_tick = self.last_tick

    def snapshot(self) -> dict[str, Any]:
        """The page's JSON."""
        with self._lock:
            return {"status": self.status, "reason": self.reason, "tree": self.tree,
                    "tip": self.tip, "steps": list(self.steps), "guards": dict(self.guards),
                    "t_s": round(self.t_s, 1), "tick": self.tick, "stop_tick": self.stop_tick,
                    "halt_tick": self.halt_tick, "shape": self.shape, "letters": self.letters,
                    "feedback": dict(self.feedback), "stats": self.stats}
