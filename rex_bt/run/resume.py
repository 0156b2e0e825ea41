"""Carry a saved, halted run on: its context on a new event bus, the arm back to its work."""

from __future__ import annotations

from rex_bt.behaviours.context import RunContext
from rex_bt.interface import MonitoredGround
from rex_bt.record.event_kinds import ResumeEvent
from rex_bt.record.events import EventBus
from rex_bt.run.halting import return_to_work
from rex_bt.run.saved import SavedRun
from rex_bt.safety.monitor import SafetyMonitor


def resume_context(saved: SavedRun, bus: EventBus) -> tuple[RunContext, MonitoredGround, int]:
    """The saved run's context on a new event bus: its log so far replayed to the new listeners.

    Args:
        saved: the loaded, checked halted run.
        bus: the resumed run's event bus (its listeners).

    Returns:
        The context, the ground and the ticks run so far.
    """
    ctx = saved.ctx
    bus.replay(ctx.bus.events)
    bus.t_s, bus.tick = ctx.clock_s, saved.ticks
    ctx.bus = bus
    if ctx.outcome == "halted":  # a fault's halt; an outcome the evaluation chose stays
        ctx.outcome, ctx.reason = None, ""
    if isinstance(ctx.safety, SafetyMonitor):
        ctx.safety.clear_halt()
    bus.publish(ResumeEvent("resumed from a saved state", saved.ticks))
    return_to_work(ctx)
    return ctx, saved.ground, saved.ticks
