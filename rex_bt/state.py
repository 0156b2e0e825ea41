"""Save a halted run to disk and load it again, so `rex run --resume STATE` carries it on.

Design: at a halt the tree has already stopped the running leaf, which left its undone work in
`ctx.interrupted`. Everything else that decides the rest of the run lives in two objects, pickled
together (so shared references such as the tally stay shared): the supervisor's `RunContext`
(world model, knowledge and planner state, strategy caches, tally, link counters, the machine's
q and tool, the safety monitor with the fault schedule's fired events, the steps and the events so
far, which are the log) and the ground (`SimulatedSite`: soil arrays, RNG state, clock, gas).
Left out and rebuilt on load: the pinocchio arm (reloaded from the scenario's truck), the tree
(rebuilt by the runner, whose re-entered activity takes its plan from `ctx.interrupted`) and the
event listeners (the resumed run's own). The file is written to a temporary name in the same
folder and then `os.replace`d, so a crash never leaves a half-written state.
"""

from __future__ import annotations

import os
import pickle
import tempfile
from dataclasses import dataclass
from pathlib import Path

from rex_bt.behaviours.context import RunContext
from rex_bt.errors import RexError
from rex_bt.events import EventBus
from rex_bt.sim.site import SimulatedSite

STATE_VERSION = 1


class StateError(RexError):
    """A state file cannot be read back."""


@dataclass
class SavedRun:
    """A halted run: the supervisor's context, the ground, and how far the loop had come."""

    version: int
    ctx: RunContext
    ground: SimulatedSite
    ticks: int
    strategy: str
    seed: int


def save_state(path: str | Path, saved: SavedRun) -> Path:
    """Write `saved` atomically (temp file + os.replace); listeners and the arm stay out."""
    target = Path(path)
    bus, machine = saved.ctx.bus, saved.ctx.machine
    listeners, arm = bus._listeners, machine.arm
    bus._listeners, machine.arm = [], None  # type: ignore[assignment]
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", dir=target.parent or Path("."))
        with os.fdopen(fd, "wb") as f:
            pickle.dump(saved, f, protocol=pickle.HIGHEST_PROTOCOL)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, target)
    finally:
        bus._listeners, machine.arm = listeners, arm
    return target


def load_state(path: str | Path) -> SavedRun:
    """Read a state file and reload the arm model it left out."""
    from rex_bt.machine import Machine

    try:
        with open(path, "rb") as f:
            saved = pickle.load(f)
    except (OSError, pickle.UnpicklingError, EOFError, AttributeError) as err:
        raise StateError(f"{path}: cannot read the saved run: {err}") from err
    if not isinstance(saved, SavedRun) or saved.version != STATE_VERSION:
        raise StateError(f"{path}: not a REX state file of version {STATE_VERSION}")
    saved.ctx.machine.arm = Machine(saved.ctx.scenario).arm
    return saved


def resume_context(saved: SavedRun, bus: EventBus) -> tuple[RunContext, SimulatedSite, int]:
    """The saved run's context on a new event bus: its log so far replayed to the new listeners."""
    from rex_bt.safety.monitor import SafetyMonitor

    ctx = saved.ctx
    old = ctx.bus
    bus.events = list(old.events)
    for event in old.events:
        for listener in bus._listeners:
            listener(event)
    bus.t_s, bus.tick = ctx.clock_s, saved.ticks
    ctx.bus = bus
    ctx.outcome, ctx.reason = None, ""
    if isinstance(ctx.safety, SafetyMonitor):
        ctx.safety.clear_halt()
    bus.emit("resume", reason="resumed from a saved state", ticks=saved.ticks)
    return ctx, saved.ground, saved.ticks
