"""What a halt does after py_trees has stopped the running leaf: the arm to a safe state."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from rex_bt.machine import TimedMotion
from rex_bt.record.event_kinds import HaltEvent, ResumeEvent, SafeStateEvent
from rex_bt.run.saved import SavedRun
from rex_bt.run.state import save_state
from rex_bt.safety.monitor import SafetyMonitor
from rex_bt.safety.operator import Operator
from rex_bt.safety.run_view import GuardedRun


def safe_state(ctx: GuardedRun) -> None:
    """Motion stopped (done by the halt), tool off, then stow where stowing is safe.

    Args:
        ctx: the halted run's context (its machine, link and bus).
    """
    monitor = ctx.safety
    person = isinstance(monitor, SafetyMonitor) and monitor.reading.person_in_zone
    ctx.bus.publish(SafeStateEvent(tool_off=True, stowed=not person))
    ctx.add_halt_overhead(0.0)  # a halted run reports its overhead, even when nothing moved
    if person:  # never move the arm with someone in the danger zone
        return
    q_before = tuple(float(v) for v in ctx.machine.q)
    motion = ctx.machine.stow()
    if motion is not None:
        if ctx.halt_q is None:  # after several halts, the arm returns to where work stopped
            ctx.halt_q = q_before
        _spend(ctx, motion)


def _spend(ctx: GuardedRun, motion: TimedMotion) -> None:
    """A motion only the halt needs: driven, timed on both clocks, counted as overhead."""
    ctx.move_arm(motion)
    ctx.spend(motion.duration_s)
    ctx.add_halt_overhead(motion.duration_s)


def return_to_work(ctx: GuardedRun) -> None:
    """On resume, move the arm back from its stow to where the halt found it.

    A command broken off mid-way moves back to its first undone pass itself (`resume_command`),
    so then the arm stays put; otherwise the run carries on from the very pose it left, as the
    unbroken run would, and the move is counted in `halt_overhead_s`.

    Args:
        ctx: the resumed run's context; its `halt_q` says where the halt was.
    """
    q_to, ctx.halt_q = ctx.halt_q, None
    held = ctx.interrupted
    if q_to is None or (held is not None and held.resend is not None):
        return
    motion = ctx.machine.joint_move(np.array(q_to, dtype=float))
    if motion is not None:
        ctx.machine.q = np.array(q_to, dtype=float)
        _spend(ctx, motion)


def halt_reason(ctx: GuardedRun) -> str:
    """Why the tree failed: the guard's reason, else the activity's.

    Args:
        ctx: the halted run's context.

    Returns:
        One sentence for the listing and the outcome event.
    """
    monitor = ctx.safety
    if isinstance(monitor, SafetyMonitor) and monitor.halt_kind is not None:
        return monitor.halt_reason
    return ctx.failure or "a safety guard halted the run"


def guard_halted(ctx: GuardedRun) -> bool:
    """Tell whether a safety guard halted the run (even after the evaluation chose its outcome).

    A stop between the last evaluation and the Stop leaf halts a run whose outcome is chosen
    but not yet reached: it is a halt like any other, not a failure to tick past.

    Args:
        ctx: the run's context.

    Returns:
        True when a guard's halt is in force.
    """
    monitor = ctx.safety
    return isinstance(monitor, SafetyMonitor) and monitor.halt_kind is not None


def resumable(ctx: GuardedRun) -> bool:
    """Only an operator stop waits for Resume; gas and failed tools end the run.

    Args:
        ctx: the halted run's context.

    Returns:
        True when the halt was an operator stop.
    """
    monitor = ctx.safety
    return isinstance(monitor, SafetyMonitor) and monitor.halt_kind == "stop"


def handle_halt(saved: SavedRun, operator: Operator | None,
                state_path: str | Path | None) -> bool:
    """After the tree halted: safe state, state to disk; True when the operator resumes.

    Args:
        saved: the halted run, as it would be saved.
        operator: the console's Stop/Resume (None: unattended).
        state_path: where to save the run (None: not saved).

    Returns:
        True when the operator resumed and the tick loop goes on.
    """
    ctx = saved.ctx
    ctx.bus.publish(HaltEvent(halt_reason(ctx)))
    safe_state(ctx)
    if state_path is not None:
        save_state(state_path, saved)
    if operator is None or not resumable(ctx) or not operator.wait_for_resume():
        return False
    assert isinstance(ctx.safety, SafetyMonitor)
    ctx.safety.clear_halt()
    ctx.bus.publish(ResumeEvent("the operator pressed Resume"))
    return_to_work(ctx)
    return True
