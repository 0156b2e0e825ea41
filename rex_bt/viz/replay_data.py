"""What the recording's panel replays, collected from the events: tree snapshots, marks, state.

Everything is kept with its (tick, simulated time); `as_json(time_map)` places it on the
animation's clock. Ticks that show something (a tree change, a step, a mark) at one simulated
instant get one beat each (`beats()`), in tick order, so the panel can show them one by one.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from rex_bt.record.event_kinds import (
    BlackboardEvent,
    CommandEvent,
    GuardEvent,
    HaltEvent,
    OutcomeEvent,
    ResumeEvent,
    StepEvent,
    ToolChangeEvent,
    TreeShapeEvent,
    TreeStatusEvent,
    WorldModelEvent,
)
from rex_bt.record.events import Event
from rex_bt.viz.timeline import TimeMap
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

    def take(self, event: Event) -> None:
        """Keep what the panel needs of one event."""
        match event.payload:
            case TreeShapeEvent(nodes=nodes):
                self.shape = [dict(node) for node in nodes]
            case TreeStatusEvent(status=letters) as snapshot:
                self._add(self.snapshots, event, st=letters, fb=snapshot.feedback_by_index)
            case StepEvent(n=n):
                self._add(self.steps, event, n=n)
            case GuardEvent() as guard:
                self._guard(event, guard)
            case HaltEvent() as halt if halt.of_run:  # not the halt of a command under way
                self._add(self.marks, event, kind="halt", text=f"halt: {halt.reason}")
            case ResumeEvent(reason=reason):
                self._add(self.marks, event, kind="resume", text=f"resume: {reason}")
            case ToolChangeEvent() as change:
                self._add(self.marks, event, kind="tool",
                          text=f"tool change: {change.from_tool} -> {change.to_tool}")
                self._add(self.state, event, f="tool", v=change.to_tool)
            case OutcomeEvent() as outcome:
                self._add(self.marks, event, kind="outcome",
                          text=f"outcome: {outcome.outcome} - {outcome.reason}")
            case BlackboardEvent() as write:
                self._add(self.state, event, f=f"bb:{write.key}", v=str(write.value))
            case CommandEvent() as command:
                self._add(self.state, event, f="command",
                          v=f"{command.tool} heading {command.heading}, {command.passes} passes "
                            f"{box_text(command.volume)}".strip())
            case WorldModelEvent() as change:
                self._world_model(event, change)

    def _add(self, items: list[_Item], event: Event, **data: Any) -> None:
        items.append(_Item(event.tick, event.t_s, data))

    def _guard(self, event: Event, guard: GuardEvent) -> None:
        name, state = guard.guard, guard.state
        before = self._guards.get(name, "ok")
        self._guards[name] = state
        text = f"{name}: {state}" + (f" ({guard.detail})" if guard.detail else "")
        if state in _MARKED_GUARD_STATES:
            self._add(self.marks, event, kind="pause" if state == "paused" else "fault",
                      text=text)
        elif before in _MARKED_GUARD_STATES:
            self._add(self.marks, event, kind="clear", text=text)
        self._add(self.state, event, f=f"guard:{name}", v=f"{state} {guard.detail}".strip())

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

    # --- the clock ------------------------------------------------------------------------
    def _shown(self) -> list[_Item]:
        return self.snapshots + self.steps + self.marks

    def beats(self) -> dict[float, int]:
        """Ticks to show at each simulated instant [s] (for `TimeMap.build`)."""
        ticks: dict[float, set[int]] = {}
        for item in self._shown():
            ticks.setdefault(round(item.t_s, _EPS_DIGITS), set()).add(item.tick)
        return {t: len(v) for t, v in ticks.items()}

    def as_json(self, time_map: TimeMap) -> dict[str, Any]:
        """Everything on the animation clock: key `a` [animation s] on every item."""
        order: dict[tuple[float, int], int] = {}
        by_instant: dict[float, list[int]] = {}
        for item in self._shown():
            by_instant.setdefault(round(item.t_s, _EPS_DIGITS), []).append(item.tick)
        for t, ticks in by_instant.items():
            for k, tick in enumerate(sorted(set(ticks))):
                order[(t, tick)] = k

        def place(items: list[_Item]) -> list[dict[str, Any]]:
            out = []
            for item in items:
                t = round(item.t_s, _EPS_DIGITS)
                k = order.get((t, item.tick))
                if k is None:  # state changes: at the first beat of a later-shown tick
                    k = max((o for (tt, tick), o in order.items()
                             if tt == t and tick <= item.tick), default=0)
                out.append({"a": round(time_map(item.t_s, k), 4), "t": round(item.t_s, 3),
                            "tick": item.tick, **item.data})
            return out

        return {"shape": self.shape, "snaps": place(self.snapshots), "marks": place(self.marks),
                "state": place(self.state), "step_a": [x["a"] for x in place(self.steps)]}
