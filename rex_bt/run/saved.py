"""A halted run as data: the supervisor's context, the ground, and how far the loop had come."""

from __future__ import annotations

from dataclasses import dataclass

from rex_bt.behaviours.context import RunContext
from rex_bt.interface import MonitoredGround


@dataclass
class SavedRun:
    """A halted run: the supervisor's context, the ground, and how far the loop had come."""

    version: int
    ctx: RunContext
    ground: MonitoredGround  # only the simulator's can be saved (rex_bt.run.state)
    ticks: int
    strategy: str
    seed: int
