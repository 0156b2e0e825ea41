"""The safety monitor: the sensors read once per tick, the guards' states, why the run halted."""

from __future__ import annotations

from dataclasses import dataclass, field

from rex_bt.interface import SiteSensors
from rex_bt.safety.faults import FaultSchedule


@dataclass
class GuardState:
    """One guard's latest state, for the listing and the console."""

    state: str  # "ok", "paused", "halted", "degraded", "refused"
    detail: str = ""


@dataclass
class SafetyMonitor:
    """Read everywhere by the guards; saved with the run (the fault schedule's fired events too)."""

    schedule: FaultSchedule
    reading: SiteSensors = field(default_factory=lambda: SiteSensors(0.0, False))
    states: dict[str, GuardState] = field(default_factory=dict)
    halt_kind: str | None = None  # "stop", "gas", "health" once a guard has halted the run
    halt_reason: str = ""
    stop_pending: str = ""  # a `stop` fault fired: halts like the operator's button

    def halt(self, kind: str, reason: str) -> None:
        """Record why a guard halts the run."""
        if self.halt_kind is None:
            self.halt_kind, self.halt_reason = kind, reason

    def clear_halt(self) -> None:
        """Forget the halt (the operator resumed, or a saved run is resumed)."""
        self.halt_kind, self.halt_reason, self.stop_pending = None, "", ""
