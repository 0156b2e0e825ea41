"""What the safety layer sees of a run: the part of the `RunContext` its guards and halts use.

A protocol, so `rex_bt.safety` imports nothing from `rex_bt.behaviours` (the leaves, whose
`Operate` itself uses the safety layer's `interrupted` work): the run context fits it as it is.
"""

from __future__ import annotations

from typing import Protocol

from rex_bt.interface import CountingLink, ToolName
from rex_bt.knowledge.evaluation import Knowledge
from rex_bt.machine import Machine, TimedMotion
from rex_bt.record.events import EventBus
from rex_bt.record.results import Step
from rex_bt.safety.interrupted import Interrupted
from rex_bt.safety.monitor import SafetyMonitor
from rex_bt.vocabulary import ActivityName, PathName
from rex_bt.world.geometry import Cuboid
from rex_bt.world.scenario_types import SiteSpec


class GuardedRun(Protocol):
    """A run as the guards and the halt handling read and change it."""

    halt_q: tuple[float, ...] | None  # the arm where a halt stowed it from

    @property
    def safety(self) -> SafetyMonitor | None:
        """The run's `SafetyMonitor` (None: no guards fitted)."""

    @property
    def interrupted(self) -> Interrupted | None:
        """The work a halt left undone (`Interrupted`), or None."""

    @property
    def knowledge(self) -> Knowledge:
        """The rulebook's knowledge (its health and gas rules)."""

    @property
    def scenario(self) -> SiteSpec:
        """What the supervisor knows of the site and its tools."""

    @property
    def link(self) -> CountingLink:
        """The counted link to the ground."""

    @property
    def bus(self) -> EventBus:
        """The run's events."""

    @property
    def machine(self) -> Machine:
        """The arm and its mounted tool."""

    @property
    def clock_s(self) -> float:
        """The supervisor's clock [s]."""

    @property
    def max_tick_s(self) -> float:
        """The most simulated time one tick may spend [s]."""

    @property
    def tool_override(self) -> dict[ActivityName, ToolName]:
        """Activity -> the tool a health rule swapped in."""

    @property
    def path(self) -> PathName:
        """The enabled path."""

    @property
    def failure(self) -> str | None:
        """Why the activity cannot go on, or None."""

    def add_step(self, activity: str, region: str, reason: str, rule: str) -> Step:
        """One line of the explanation listing."""

    def spend(self, dt_s: float) -> None:
        """Let `dt_s` of simulated time pass on the supervisor's and the ground's clocks."""

    def add_halt_overhead(self, dt_s: float) -> None:
        """Count time spent only because of a halt."""

    def publish_motion(self, motion: TimedMotion, t0_s: float | None = None,
                       swept: Cuboid | None = None) -> None:
        """A timed arm motion as a `motion` event."""

    def move_arm(self, motion: TimedMotion) -> None:
        """A free move between commands, driven by the ground and published."""
