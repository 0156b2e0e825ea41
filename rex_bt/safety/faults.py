"""The fault schedule: injected events at simulated times, deterministic (world file or `--fault`).

The ground honours every kind but `stop` (its gas detector, perimeter sensor and the tools'
self-tests read them: `sim/monitoring.py`); `stop`, an operator pressing Stop, is an event of the
world around the machine, so this schedule produces it.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field, replace

from rex_bt.world.scenario_types import Fault, Scenario


def parse_fault(text: str, scenario: Scenario) -> Fault:
    """One fault written as in a world file's `faults:` list, with the world file's own parser."""
    from rex_bt.errors import RexError, WorldFileError
    from rex_bt.world.scenario import _fault
    from rex_bt.world.schema_check import Doc

    try:
        return _fault(Doc("{}", "--fault"), "--fault", text, scenario.tools)
    except WorldFileError as err:  # one "--fault", not the file-and-field prefix of a world file
        raise RexError(f"--fault {text!r}: expected {err.expected}, found {err.found}") from None


def with_faults(scenario: Scenario, texts: Iterable[str]) -> Scenario:
    """Return the scenario with more faults appended (the ground then honours them too)."""
    extra = tuple(parse_fault(t, scenario) for t in texts)
    return replace(scenario, faults=scenario.faults + extra) if extra else scenario


def active(fault: Fault, now_s: float) -> bool:
    """Tell whether an interval fault is on at `now_s` (a fault without an end stays on)."""
    return fault.at_s <= now_s and (fault.until_s is None or now_s < fault.until_s)


@dataclass
class FaultSchedule:
    """The injected faults of one run; one-shot `stop` events fire once when their time comes."""

    faults: tuple[Fault, ...]
    fired: set[int] = field(default_factory=set)

    @classmethod
    def of(cls, scenario: Scenario) -> FaultSchedule:
        """Return the schedule of a scenario's faults."""
        return cls(tuple(scenario.faults))

    def stop_due(self, now_s: float) -> Fault | None:
        """Fire the first `stop` event whose time has come and that has not fired yet."""
        for i, f in enumerate(self.faults):
            if f.kind == "stop" and i not in self.fired and f.at_s <= now_s:
                self.fired.add(i)
                return f
        return None



def describe(faults: Sequence[Fault]) -> list[str]:
    """Write the faults as in a world file, for the log and the console."""
    out = []
    for f in faults:
        span = f"{f.at_s:g}s" + (f"-{f.until_s:g}s" if f.until_s is not None else "")
        out.append(f"{f.kind}@{span}" + (f":{f.detail}" if f.detail else ""))
    return out

