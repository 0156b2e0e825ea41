"""The simulated site's monitoring instruments: the perimeter sensor and the tools' self-tests.

They read the world's injected faults (`person`, `primary_fault`, `secondary_fault`,
`scanner_fault`), as a real site's instruments would read the site: from the ground, never from
the supervisor's own schedule.
"""

from __future__ import annotations

from collections.abc import Sequence

from rex_bt.interface import FAULT_OF_TOOL
from rex_bt.world.scenario_types import Fault

_TOOL_OF_FAULT = {kind: tool for tool, kind in FAULT_OF_TOOL.items()}  # fault kind -> tool


def _on(fault: Fault, now_s: float) -> bool:
    """An interval fault is on from its time to its end (none: it stays on)."""
    return fault.at_s <= now_s and (fault.until_s is None or now_s < fault.until_s)


def person_in_zone(faults: Sequence[Fault], now_s: float) -> bool:
    """Whether the perimeter sensor sees someone in the danger zone at `now_s`."""
    return any(f.kind == "person" and _on(f, now_s) for f in faults)


def tool_faults(faults: Sequence[Fault], now_s: float) -> tuple[str, ...]:
    """The tools (or `scanner:<sensor>`) whose self-test reports a fault at `now_s`."""
    out: list[str] = []
    for f in faults:
        tool = _TOOL_OF_FAULT.get(f.kind)
        if tool is not None and _on(f, now_s):
            name = f"{tool}:{f.detail}" if f.detail else tool
            if name not in out:
                out.append(name)
    return tuple(out)
