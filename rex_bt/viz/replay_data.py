"""What the recording's panel replays, collected from the events: tree snapshots, marks, state.

Everything is kept with its (tick, simulated time); `as_json(time_map)` places it on the
animation's clock. Ticks that show something (a tree change, a step, a mark) at one simulated
instant get one beat each (`beats()`), in tick order, so the panel can show them one by one.
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass, field
from typing import Any

from rex_bt.record.event_kinds import (
    BlackboardEvent,
    CommandEvent,
    GuardEvent,
    HaltEvent,
    OutcomeEvent,
    ReportEvent,
    ResumeEvent,
    StepEvent,
    ToolChangeEvent,
    TreeShapeEvent,
    TreeStatusEvent,
    WorldModelEvent,
)
from rex_bt.record.events import Event
from rex_bt.viz.timeline import TimeMap
from rex_bt.viz.words import guard_text, tool_change_text, value_text
from rex_bt.world.geometry import Cuboid

_EPS_DIGITS = 6  # simulated instants closer than a microsecond are one instant
_MARKED_GUARD_STATES = {"paused", "halted", "degraded", "refused"}
_OBJECT_CHANGES = {"object_added", "object_updated", "object_extended", "target_identified"}


@dataclass
class _Item:
    tick: int
    t_s: float
    data: dict[str, Any]


def box_text(bounds: Cuboid) -> str:
    """`x 0.76, y 0.30, depth 0.77 m, 0.05 x 1.52 x 0.05 m`: the centre, depth positive down."""
    cx, cy, cz = ((a + b) / 2 for a, b in zip(bounds.lo, bounds.hi, strict=True))
    size = " x ".join(f"{b - a:.2f}" for a, b in zip(bounds.lo, bounds.hi, strict=True))
    depth = max(0.0, round(-cz, 9))  # as the listing and the world file: positive down
    return f"x {cx:.2f}, y {cy:.2f}, depth {depth:.2f} m, {size} m"


@dataclass
class ReplayData:
    """A listener's memory of the run for the panel (feed it every event with `take`)."""

    shape: list[dict[str, Any]] = field(default_factory=list)
    snapshots: list[_Item] = field(default_factory=list)
    steps: list[_Item] = field(default_factory=list)
    marks: list[_Item] = field(default_factory=list)
    state: list[_Item] = field(default_factory=list)
    _guards: dict[str, str] = field(default_factory=dict)
    ticks: int = 0  # ticks run (the statistics' count: the last tick's number + 1)
    _order: dict[float, list[int]] | None = None  # per instant, its shown ticks (cached)

    def take(self, event: Event) -> None:
        """Keep what the panel needs of one event."""
        self.ticks = max(self.ticks, event.tick + 1)
        match event.payload:
            case TreeShapeEvent(nodes=nodes):
                self.shape = [dict(node) for node in nodes]
            case TreeStatusEvent(status=letters) as snapshot:
                self._add(self.snapshots, event, st=letters, fb=snapshot.feedback_by_index)
            case StepEvent(n=n):
                self._add(self.steps, event, n=n)
                self._add(self.state, event, f="command", v="")  # the new step's own, once sent
            case GuardEvent() as guard:
                self._guard(event, guard)
            case HaltEvent() as halt:
                self._add(self.state, event, f="command", v="")  # nothing is under way after it
                if halt.of_run:  # not only the halt of a command under way
                    self._add(self.marks, event, kind="halt", text=f"halt: {halt.reason}")
            case ReportEvent(kind="work", strikes=int(struck)) if struck > 0:
                self._add(self.marks, event, kind="strike",
                          text=f"strike: {struck} buried object{'s' if struck > 1 else ''} struck")
                self._add(self.state, event, f="command", v="")
            case ReportEvent():
                self._add(self.state, event, f="command", v="")  # the command has reported
            case ResumeEvent(reason=reason):
                self._add(self.marks, event, kind="resume", text=f"resume: {reason}")
            case ToolChangeEvent() as change:
                self._add(self.marks, event, kind="tool",
                          text=tool_change_text(change.from_tool, change.to_tool))
                self._add(self.state, event, f="tool", v=change.to_tool)
            case OutcomeEvent() as outcome:
                self._add(self.marks, event, kind="outcome", outcome=str(outcome.outcome),
                          text=f"outcome: {outcome.outcome} - {outcome.reason}")
                self._add(self.state, event, f="outcome",
                          v=f"{outcome.outcome} - {outcome.reason}")
            case BlackboardEvent() as write:
                self._add(self.state, event, f=f"bb:{write.key}", v=value_text(write.value))
            case CommandEvent() as command:
                self._add(self.state, event, f="command",
                          v=f"{command.tool} heading {command.heading}, {command.passes} passes "
                            f"{box_text(command.volume)}".strip())
            case WorldModelEvent() as change:
                self._world_model(event, change)

    def _add(self, items: list[_Item], event: Event, **data: Any) -> None:
        self._order = None
        items.append(_Item(event.tick, event.t_s, data))

    def _guard(self, event: Event, guard: GuardEvent) -> None:
        name, state = guard.guard, guard.state
        before = self._guards.get(name, "ok")
        self._guards[name] = state
        text = f"{name}: {guard_text(state, guard.detail)}"
        if state in _MARKED_GUARD_STATES:
            self._add(self.marks, event, kind="pause" if state == "paused" else "fault",
                      text=text)
        elif before in _MARKED_GUARD_STATES:
            self._add(self.marks, event, kind="clear", text=text)
        self._add(self.state, event, f=f"guard:{name}", v=guard_text(state, guard.detail))

    def _world_model(self, event: Event, change: WorldModelEvent) -> None:
        if change.change in _OBJECT_CHANGES and change.bounds is not None:
            unc = change.uncertainty_m or 0.0
            self._add(self.state, event, f=f"obj:{change.name}",
                      v=f"{change.role or 'object'}, {change.status or '?'}, "
                        f"{box_text(change.bounds)}, \u00b1{unc:.3f} m")
        elif change.change == "domain_active":
            self._add(self.state, event, f="domain", v=change.name)
        elif change.change == "domain_completed":
            self._add(self.state, event, f="domain", v="(none)")

    def evidence(self, lines: list[str]) -> None:
        """The result's evidence and strike lines (issue 28), shown from the outcome on."""
        outcome = next((m for m in self.marks if m.data["kind"] == "outcome"), None)
        if outcome is not None and lines:
            self.state.append(_Item(outcome.tick, outcome.t_s, {"f": "evidence",
                                                                "v": "\n".join(lines)}))
            self._order = None

    def name_strike(self, strike: Any) -> None:
        """Name the struck object on its mark, once the run's result knows it (issue 28)."""
        for item in self.marks:
            if item.data["kind"] == "strike":
                what = strike.true_object or "a buried object"
                item.data["text"] = (f"strike: {what} struck by the {strike.command}; "
                                     f"believed there: {strike.believed}")
                item.data["object"] = what
                return

    # --- the clock ------------------------------------------------------------------------
    def _shown(self) -> list[_Item]:
        return self.snapshots + self.steps + self.marks

    def beats(self) -> dict[float, int]:
        """Ticks to show at each simulated instant [s] (for `TimeMap.build`)."""
        ticks: dict[float, set[int]] = {}
        for item in self._shown():
            ticks.setdefault(round(item.t_s, _EPS_DIGITS), set()).add(item.tick)
        return {t: len(v) for t, v in ticks.items()}

    def beat_of(self, t_s: float, tick: int) -> int:
        """Which beat at instant `t_s` shows `tick` (a tick not shown: the last one before it)."""
        if self._order is None:
            by_instant: dict[float, set[int]] = {}
            for item in self._shown():
                by_instant.setdefault(round(item.t_s, _EPS_DIGITS), set()).add(item.tick)
            self._order = {t: sorted(ticks) for t, ticks in by_instant.items()}
        ticks = self._order.get(round(t_s, _EPS_DIGITS), [])
        return max(0, bisect.bisect_right(ticks, tick) - 1)

    def as_json(self, time_map: TimeMap) -> dict[str, Any]:
        """Everything on the animation clock: key `a` [animation s] on every item."""
        beat = self.beat_of

        def place(items: list[_Item]) -> list[dict[str, Any]]:
            return [{"a": round(time_map(round(item.t_s, _EPS_DIGITS),  # the beats' knots
                                         beat(item.t_s, item.tick)), 4),
                     "t": round(item.t_s, 3), "tick": item.tick, **item.data} for item in items]

        steps, marks = place(self.steps), place(self.marks)
        return {"shape": self.shape, "snaps": _at_tick_start(place(self.snapshots), steps + marks),
                "marks": marks, "state": place(self.state), "step_a": [x["a"] for x in steps],
                "ticks": self.ticks}


def _at_tick_start(snaps: list[dict[str, Any]],
                   others: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Each tick's tree shown from the tick's first mark or step on, not from its end.

    A tick announces its step when it starts and its statuses when it ends, a tick period
    later: clicking the step must show that tick's RUNNING nodes, not the previous tick's.
    """
    first: dict[int, float] = {}
    for item in others:
        first[item["tick"]] = min(first.get(item["tick"], item["a"]), item["a"])
    return [{**s, "a": min(s["a"], first.get(s["tick"], s["a"]))} for s in snaps]
