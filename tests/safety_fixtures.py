"""Helpers for the safety tests: runs with injected faults, their events, the arm at a time."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np

from rex_bt.behaviours.context import RunContext
from rex_bt.record.events import Event
from rex_bt.record.results import RunResult
from rex_bt.run.config import RunConfig
from rex_bt.run.runner import run_scenario
from rex_bt.safety.faults import with_faults
from rex_bt.safety.operator import Operator
from rex_bt.world.scenario import load_scenario
from rex_bt.world.scenario_types import Scenario

WORLD = Path(__file__).resolve().parent.parent / "worlds" / "paper_example.yaml"
TIMELESS = ("sim_time_s", "ticks", "halt_overhead_s")


@lru_cache(maxsize=1)
def paper() -> Scenario:
    """The paper's example, loaded once."""
    return load_scenario(WORLD)


@dataclass
class Recorder:
    """Keeps every event of a run."""

    events: list[Event] = field(default_factory=list)

    def __call__(self, event: Event) -> None:
        """Record one event."""
        self.events.append(event)

    def of(self, kind_: str, **match: Any) -> list[Event]:
        """The events of `kind` whose data match."""
        return [e for e in self.events if e.kind == kind_
                and all(e.data.get(k) == v for k, v in match.items())]


def run_with(faults: list[str], config: RunConfig | None = None, *,
             operator: Operator | None = None,
             on_tick: Callable[[RunContext], None] | None = None) -> tuple[RunResult, Recorder]:
    """Run the paper's example with these faults; the result and every event."""
    rec = Recorder()
    result = run_scenario(with_faults(paper(), faults), config or RunConfig(), listeners=(rec,),
                          operator=operator, on_tick=on_tick)
    return result, rec


@lru_cache(maxsize=1)
def unbroken() -> RunResult:
    """The paper's example with no fault."""
    return run_scenario(paper())


def stats_without_time(result: RunResult) -> dict[str, Any]:
    """The JSON statistics but the simulated time and the tick count."""
    stats = result.as_json()["stats"]
    return {k: v for k, v in stats.items() if k not in TIMELESS}


def commanded_q(events: list[Event], t_s: float) -> np.ndarray:
    """The arm's commanded configuration at `t_s`, from the `motion` events before it."""
    motions = [e for e in events if e.kind == "motion" and e.data["t0_s"] <= t_s + 1e-6]
    m = motions[-1].data
    times, q = np.asarray(m["times_s"]), np.asarray(m["q"])
    local = t_s - m["t0_s"]
    return np.array([np.interp(local, times, q[:, j]) for j in range(q.shape[1])])
