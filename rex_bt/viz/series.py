"""Time series of a run for the plots under the timeline: clearance, gas, volume, tool.

Fed every event (`take`); each series is a list of (tick, simulated s, value). The primary's
clearance is the recording's own measure (its swept box to the nearest true object, as the
closest-approach marker draws it); the gas reading is the one the "Read sensors" guard reports.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Any

from rex_bt.record.event_kinds import ReportEvent, ToolChangeEvent, TreeShapeEvent, TreeStatusEvent
from rex_bt.record.events import Event

_GAS = re.compile(r"gas ([0-9.]+) ppm")
# what each plot is: key, title, unit (a "band" plot shows a word per span, not a number)
PLOTS = (("clearance_m", "primary clearance", "m"), ("gas_ppm", "gas", "ppm"),
         ("removed_m3", "volume removed", "m\u00b3"), ("tool", "tool in use", "band"))


@dataclass
class SeriesData:
    """The series, as the events arrive."""

    points: dict[str, list[tuple[int, float, Any]]] = field(
        default_factory=lambda: {key: [] for key, _, _ in PLOTS})
    _sensors: str | None = None  # the "Read sensors" node's index in the snapshots
    _removed_m3: float = 0.0

    def take(self, event: Event) -> None:
        """Keep what a plot shows of one event."""
        match event.payload:
            case TreeShapeEvent(nodes=nodes):
                self._sensors = next((str(n["i"]) for n in nodes if n["name"] == "Read sensors"),
                                     None)
            case TreeStatusEvent() as status if self._sensors is not None:
                found = _GAS.search(status.feedback_by_index.get(self._sensors, ""))
                if found:
                    self._add("gas_ppm", event, float(found.group(1)))
            case ReportEvent(kind="work", removed_m3=float(removed)):
                self._removed_m3 += removed
                self._add("removed_m3", event, round(self._removed_m3, 4))
            case ToolChangeEvent(to_tool=tool):
                self._add("tool", event, tool)

    def clearance(self, tick: int, t_s: float, distance_m: float) -> None:
        """A primary pass's clearance to the nearest true object [m]."""
        self.points["clearance_m"].append((tick, t_s, round(distance_m, 4)))

    def _add(self, key: str, event: Event, value: Any) -> None:
        series = self.points[key]
        if series and series[-1][2] == value:
            return  # a plot needs the changes only
        series.append((event.tick, event.t_s, value))

    def as_json(self, anim: Any) -> list[dict[str, Any]]:
        """The plots, each point placed on the animation clock by `anim(t_s, tick)`."""
        return [{"key": key, "title": title, "unit": unit,
                 "pts": [[round(anim(t_s, tick), 4), round(t_s, 2), value]
                         for tick, t_s, value in self.points[key]]}
                for key, title, unit in PLOTS]
