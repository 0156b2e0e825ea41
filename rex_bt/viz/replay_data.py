"""What the recording's panel replays, collected from the events: tree snapshots, marks, state.

Everything is kept with its (tick, simulated time); `as_json(time_map)` places it on the
animation's clock. Ticks that show something (a tree change, a step, a mark) at one simulated
instant get one beat each (`beats()`), in tick order, so the panel can show them one by one.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from rex_bt.run.events import Event
from rex_bt.viz.timeline import TimeMap

_EPS_DIGITS = 6  # simulated instants closer than a microsecond are one instant
_MARKED_GUARD_STATES = {"paused", "halted", "degraded", "refused"}
_OBJECT_CHANGES = {"object_added", "object_updated", "object_extended", "target_identified"}


@dataclass
class _Item:
    tick: int
    t_s: float
    data: dict[str, Any]


def _box_text(bounds: dict[str, float]) -> str:
    lo = [bounds["min_x"], bounds["min_y"], bounds["min_z"]]
    hi = [bounds["max_x"], bounds["max_y"], bounds["max_z"]]
    centre = ", ".join(f"{(a + b) / 2:.2f}" for a, b in zip(lo, hi, strict=True))
    size = " x ".join(f"{b - a:.2f}" for a, b in zip(lo, hi, strict=True))
    return f"at ({centre}) m, {size} m"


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
        handler = getattr(self, f"_on_{event.kind}", None)
        if handler is not None:
            handler(event)

    def _add(self, items: list[_Item], event: Event, **data: Any) -> None:
        items.append(_Item(event.tick, event.t_s, data))

    def _on_tree_shape(self, event: Event) -> None:
        self.shape = list(event.data.get("nodes", []))

    def _on_tree_status(self, event: Event) -> None:
        self._add(self.snapshots, event, st=event.data.get("status", ""),
                  fb=dict(event.data.get("feedback", {})))

    def _on_step(self, event: Event) -> None:
        self._add(self.steps, event, n=event.data.get("n"))

    def _on_guard(self, event: Event) -> None:
        d = event.data
        name, state = str(d.get("guard", "")), str(d.get("state", ""))
        before = self._guards.get(name, "ok")
        self._guards[name] = state
        text = f"{name}: {state}" + (f" ({d['detail']})" if d.get("detail") else "")
        if state in _MARKED_GUARD_STATES:
            self._add(self.marks, event, kind="pause" if state == "paused" else "fault",
                      text=text)
        elif before in _MARKED_GUARD_STATES:
            self._add(self.marks, event, kind="clear", text=text)
        self._add(self.state, event, f=f"guard:{name}", v=f"{state} {d.get('detail', '')}".strip())

    def _on_halt(self, event: Event) -> None:
        if "q" not in event.data:  # the halt of a command under way is not the run's halt
            self._add(self.marks, event, kind="halt", text=f"halt: {event.data.get('reason', '')}")

    def _on_resume(self, event: Event) -> None:
        self._add(self.marks, event, kind="resume", text=f"resume: {event.data.get('reason', '')}")

    def _on_tool_change(self, event: Event) -> None:
        d = event.data
        self._add(self.marks, event, kind="tool",
                  text=f"tool change: {d.get('from_tool')} -> {d.get('to_tool')}")
        self._add(self.state, event, f="tool", v=str(d.get("to_tool")))

    def _on_outcome(self, event: Event) -> None:
        d = event.data
        self._add(self.marks, event, kind="outcome",
                  text=f"outcome: {d.get('outcome')} - {d.get('reason', '')}")

    def _on_blackboard(self, event: Event) -> None:
        d = event.data
        self._add(self.state, event, f=f"bb:{d.get('key')}", v=str(d.get("value")))

    def _on_command(self, event: Event) -> None:
        d = event.data
        volume = d.get("volume")
        where = _box_text(volume) if isinstance(volume, dict) else ""
        self._add(self.state, event, f="command",
                  v=f"{d.get('tool')} heading {d.get('heading')}, {d.get('passes', 1)} passes "
                    f"{where}".strip())

    def _on_world_model(self, event: Event) -> None:
        d = event.data
        change = d.get("change")
        if change in _OBJECT_CHANGES and isinstance(d.get("bounds"), dict):
            unc = float(d.get("uncertainty_m") or 0.0)
            self._add(self.state, event, f=f"obj:{d.get('name')}",
                      v=f"{d.get('role', 'object')}, {d.get('status', '?')}, "
                        f"{_box_text(d['bounds'])}, \u00b1{unc:.3f} m")
        elif change == "domain_active":
            self._add(self.state, event, f="domain", v=str(d.get("name", "")))
        elif change == "domain_completed":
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
