"""The safety guards (paper 2.3.2), condition leaves re-checked at the top of the tree every tick.

In the reactive "Safety guards" sequence, a guard's FAILURE fails the tree (the runner halts the
run) and its RUNNING pauses it; either way py_trees stops the running leaf with `terminate(INVALID)`
in the same tick, and `Operate` halts the ground's command where it is.
"""

from __future__ import annotations

from typing import Any

from py_trees.behaviour import Behaviour
from py_trees.common import Status

from rex_bt.interface import DESTRUCTIVE_TOOLS
from rex_bt.quiet_leaf import QuietLeaf
from rex_bt.record.event_kinds import GuardEvent
from rex_bt.safety.monitor import GuardState, SafetyMonitor
from rex_bt.safety.operator import Operator
from rex_bt.safety.run_view import GuardedRun
from rex_bt.vocabulary import is_activity, tool_of
from robot.tools.registry import label_of


class Guard(QuietLeaf):
    """A guard: reads the safety monitor, publishes its state when it changes."""

    def __init__(self, name: str) -> None:
        super().__init__(name)
        self.operator: Operator | None = None
        self._ctx: GuardedRun | None = None

    def setup(self, **kwargs: Any) -> None:
        """Bind the context and the operator (`tree.setup(context=..., operator=...)`)."""
        context = kwargs.get("context")
        if context is None or not hasattr(context, "safety"):
            raise TypeError(f"{self.name}: setup needs context=RunContext, got {type(context)}")
        self._ctx = context
        op = kwargs.get("operator")
        self.operator = op if isinstance(op, Operator) else None

    @property
    def ctx(self) -> GuardedRun:
        """The run context; only valid after `setup`."""
        if self._ctx is None:
            raise RuntimeError(f"{self.name}: ticked before setup()")
        return self._ctx

    @property
    def monitor(self) -> SafetyMonitor:
        """The run's safety monitor."""
        monitor = self.ctx.safety
        assert isinstance(monitor, SafetyMonitor), "the runner fits a SafetyMonitor with guards"
        return monitor

    def report(self, state: str, detail: str = "") -> None:
        """Publish a `guard` event when this guard's state changes."""
        self.feedback_message = detail or state
        states = self.monitor.states
        old = states.get(self.name)
        if old is None or old.state != state:
            self.ctx.bus.publish(GuardEvent(self.name, state, detail))
        elif old.detail == detail:  # most ticks: the same state kept, not made again
            return
        states[self.name] = GuardState(state, detail)


class ReadSensors(Guard):
    """Read the site's monitoring sensors once per tick; fire the `stop` events that are due."""

    def __init__(self) -> None:
        super().__init__("Read sensors")

    def update(self) -> Status:
        """One reading for every guard below."""
        monitor = self.monitor
        monitor.reading = self.ctx.link.sensors()
        due = monitor.schedule.stop_due(self.ctx.clock_s)
        if due is not None:
            monitor.stop_pending = f"stop@{due.at_s:g}s (injected operator stop)"
        self.feedback_message = f"gas {monitor.reading.gas_ppm:.0f} ppm"
        return Status.SUCCESS


class OperatorStop(Guard):
    """FAILURE while the operator's Stop is pressed (or a `stop` fault fired)."""

    def __init__(self) -> None:
        super().__init__("Operator stop")

    def update(self) -> Status:
        """Halt on Stop."""
        monitor = self.monitor
        why = monitor.stop_pending or (
            self.operator.reason if self.operator and self.operator.stop_requested else "")
        if why:
            monitor.halt("stop", f"operator stop: {why}")
            self.report("halted", why)
            return Status.FAILURE
        self.report("ok")
        return Status.SUCCESS


class GasAlarm(Guard):
    """FAILURE when the gas reading is over the rulebook's alarm (`health.gas_alarm_ppm`)."""

    def __init__(self) -> None:
        super().__init__("Gas below alarm")

    def update(self) -> Status:
        """Abort on gas."""
        ppm = self.monitor.reading.gas_ppm
        alarm = self.ctx.knowledge.rules.health.gas_alarm_ppm
        if ppm > alarm:
            why = f"gas {ppm:.0f} ppm over the {alarm:.0f} ppm alarm (health.gas_alarm_ppm)"
            self.monitor.halt("gas", why)
            self.report("halted", why)
            return Status.FAILURE
        self.report("ok", f"{ppm:.0f} ppm")
        return Status.SUCCESS


class ToolHealth(Guard):
    """A tool reporting a fault stops its activity; the rulebook's `health:` says what follows."""

    def __init__(self) -> None:
        super().__init__("Tools healthy")

    def update(self) -> Status:
        """SUCCESS, RUNNING for the one tick a tool is swapped, or FAILURE to stop."""
        ctx, rules = self.ctx, self.ctx.knowledge.rules
        health = rules.health
        faults = set(self.monitor.reading.tool_faults)
        activity = ctx.path
        if not is_activity(activity) or not faults:
            self.report("ok" if not faults else "degraded", ", ".join(sorted(faults)))
            return Status.SUCCESS
        carried = ctx.scenario.tools.excavators()
        tool = ctx.tool_override.get(activity, tool_of(
            activity, rules.keyhole.non_destructive_tool, carried))
        fallback = tool_of("secondary", rules.keyhole.non_destructive_tool, carried)
        sensors = {s.kind for s in ctx.scenario.tools.scanner.sensors}
        if tool == "scanner":
            failed = {f.split(":", 1)[1] for f in faults if f.startswith("scanner:")}
            whole = "scanner" in faults or (failed >= sensors)
            action = health.on_scanner_fault if whole else (
                health.on_scanner_sensor_fault if failed else "continue")
        elif tool in faults:
            destructive = tool in DESTRUCTIVE_TOOLS
            action = health.on_primary_fault if destructive else health.on_secondary_fault
            if action == "secondary" and (not destructive or fallback in faults):
                action = "stop"  # no healthy tool to fall back on
        else:
            action = "continue"
        if action == "continue":
            self.report("degraded" if faults else "ok", ", ".join(sorted(faults)))
            return Status.SUCCESS
        if action == "secondary":
            ctx.tool_override[activity] = fallback  # the air knife, or the rule's tool
            kinds = (carried[tool].kind, carried[fallback].kind)
            ctx.add_step("fault", tool, f"the {kinds[0].replace('_', ' ')} reported a fault; the "
                         f"{kinds[1].replace('_', ' ')} carries on the {activity} work alone, "
                         "more slowly", f"health::{tool}")
            self.report("degraded", f"{tool} failed: the {label_of(fallback)} carries on the "
                        f"{activity} work (health.primary: secondary)")
            return Status.RUNNING  # this tick halts the failed tool's command
        why = f"{tool} failed during {activity} (health.{tool}: stop)"
        self.monitor.halt("health", why)
        self.report("halted", why)
        return Status.FAILURE


class Perimeter(Guard):
    """RUNNING (a pause: simulated time passes, nothing moves) while a person is in the zone."""

    def __init__(self) -> None:
        super().__init__("Danger zone clear")

    def update(self) -> Status:
        """Pause while someone is inside; carry on by itself once the zone is clear."""
        ctx = self.ctx
        if self.monitor.reading.person_in_zone:
            if self.status == Status.RUNNING:  # already paused, the command halted last tick
                ctx.spend(ctx.max_tick_s)  # the site's clock runs on while paused
            self.report("paused", "a person is inside the danger zone")
            return Status.RUNNING
        self.report("ok")
        return Status.SUCCESS


def create_guards() -> list[Behaviour]:
    """The guards in the order they are checked each tick (halts before the pause)."""
    return [ReadSensors(), OperatorStop(), GasAlarm(), ToolHealth(), Perimeter()]
