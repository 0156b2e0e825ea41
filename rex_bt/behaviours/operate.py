"""Operate states: long-running leaves that execute the plan through the machine and the ground.

Each tick spends at most `max_tick_s` of simulated time, so a guard above can halt promptly; a
halt (`terminate(INVALID)`) stops the command under way where it is.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from py_trees.common import Access, Status

from rex_bt.behaviours.base import RexBehaviour
from rex_bt.behaviours.plan import TOOL_OF, element_for
from rex_bt.interface import Command, Report, ScanCommand, ScanReport, WorkCommand, WorkReport
from rex_bt.knowledge.fallbacks import Attempt, lean_axis, standoff_of
from rex_bt.machine import Prepared, Unworkable
from rex_bt.run.event_kinds import (
    CommandEvent,
    GuardEvent,
    HaltEvent,
    ReportEvent,
    ToolChangeEvent,
)
from rex_bt.safety.interrupted import (
    Interrupted,
    Resend,
    pose_at,
    redone_s,
    rest_of,
    resume_command,
    zone_violation,
)
from rex_bt.strategies import Piece
from rex_bt.world.geometry import Cuboid

EPS_S = 1e-9
SCAN_WALL_MARGIN_M = 0.10  # the scanner housing's clearance from excavation walls [m]


def sweep_box(tile: Cuboid, pit: Cuboid, head_m: tuple[float, float], margin_m: float) -> Cuboid:
    """Where the scanner head may sweep to see `tile` from inside `pit` without touching its walls.

    The array sees the whole tile; the housing (at least a head wide) keeps `margin_m` off the
    pit's walls, so a tile smaller than the head is swept from a head-sized box shifted inwards.
    """
    lo, hi = list(tile.lo), list(tile.hi)
    for axis in (0, 1):
        a = max(tile.lo[axis], pit.lo[axis] + margin_m)
        b = min(tile.hi[axis], pit.hi[axis] - margin_m)
        head = head_m[axis]
        if b - a < head:
            first = pit.lo[axis] + margin_m + head / 2
            last = max(pit.hi[axis] - margin_m - head / 2, first)
            centre = min(max((a + b) / 2, first), last)
            a, b = centre - head / 2, centre + head / 2
        lo[axis], hi[axis] = a, b
    return Cuboid((lo[0], lo[1], lo[2]), (hi[0], hi[1], hi[2]))


@dataclass
class _Job:
    """What the machine is doing now: a command under way, or a tool change."""

    kind: str  # "command" or "tool_change"
    remaining_s: float


class Operate(RexBehaviour):
    """Send each command in turn, let simulated time pass, read the reports."""

    BLACKBOARD: ClassVar[dict[str, Access]] = {"failure": Access.WRITE,
                                               "attempts": Access.WRITE}

    def __init__(self, activity: str) -> None:
        super().__init__(f"Operate {activity}")
        self.activity = activity
        self.tool = TOOL_OF[activity]
        self._queue: list[Piece] = []
        self._job: _Job | None = None
        self._sent = 0
        self._current: tuple[object, Command, Prepared] | None = None  # the command under way
        self._resend: Resend | None = None  # the undone rest of a halted command

    def initialise(self) -> None:
        """Take the planned commands; mount the tool (a change at the rack takes time)."""
        ctx = self.ctx
        self._queue = list(ctx.pieces)
        self._sent = 0
        self._job = None
        self.tool = ctx.tool_override.get(self.activity, TOOL_OF[self.activity])
        self._resend = None
        change_left_s = 0.0
        if ctx.interrupted is not None and ctx.interrupted.activity == self.activity:
            self._queue, self._resend = ctx.interrupted.take(self.tool)  # re-entry after a halt
            change_left_s = ctx.interrupted.change_left_s
            ctx.interrupted = None
        before = ctx.machine.tool
        change_s, stowing = ctx.machine.mount(self.tool)
        if change_s == 0 and change_left_s > 0:  # the halt broke off this tool change: finish it
            self._job = _Job("tool_change", change_left_s)
        if stowing is not None:
            ctx.publish_motion(stowing)
        if change_s > 0:
            ctx.bus.publish(ToolChangeEvent(before, self.tool, round(change_s, 3)))
            self._job = _Job("tool_change", change_s)

    def update(self) -> Status:
        """Spend up to one tick's budget of simulated time on the commands."""
        ctx = self.ctx
        budget = ctx.max_tick_s
        while budget > EPS_S:
            if self._job is None:
                if self._resend is not None:
                    self._send_rest(self._resend)
                    continue
                if not self._queue:
                    return Status.SUCCESS
                piece = self._queue.pop(0)
                failure = self._start(piece)
                if failure is not None:
                    decision = ctx.decision
                    assert decision is not None
                    undone = (piece.volume, *(p.volume for p in self._queue))
                    self.fail(Attempt(self.activity, decision.rule, failure, decision, undone))
                    return Status.FAILURE
                continue
            dt = min(budget, self._job.remaining_s)
            ctx.link.advance(dt)
            ctx.advance_clock(dt)
            budget -= dt
            self._job.remaining_s -= dt
            if self._job.kind == "tool_change":
                if self._job.remaining_s <= EPS_S:
                    self._job = None
                continue
            report = ctx.link.poll()
            if report is None and self._job.remaining_s <= EPS_S:
                ctx.link.advance(1e-6)  # float sums of pass times may trail ours by an ulp
                report = ctx.link.poll()
            if report is not None:
                self._receive(report)
                self._job = None
                if isinstance(report, WorkReport) and report.halted:  # the tool failed: hold
                    self._hold(report)
                    self.feedback_message = f"holding: {', '.join(report.faults)}"
                    return Status.RUNNING
        self.feedback_message = f"{self._sent} sent, {len(self._queue)} to go"
        return Status.RUNNING if (self._queue or self._job) else Status.SUCCESS

    def terminate(self, new_status: Status) -> None:
        """On a halt, stop the machine where it is and keep the undone work; idempotent."""
        change_left_s = 0.0
        if new_status == Status.INVALID and self._job is not None and self._job.kind == "command":
            ctx = self.ctx
            current, elapsed_s = self._current, 0.0
            if current is not None:  # the arm stops where its commanded motion is now
                elapsed_s = current[2].duration_s - self._job.remaining_s
                ctx.machine.q = pose_at(current[2], elapsed_s)
            ctx.link.halt()
            report = ctx.link.poll()
            if current is not None:
                ctx.add_halt_overhead(redone_s(current[1], elapsed_s, report))
            if report is not None:
                self._receive(report)
                self._hold(report)
            ctx.bus.publish(HaltEvent(f"{self.name} halted",
                                      tuple(round(float(v), 5) for v in ctx.machine.q)))
        if new_status == Status.INVALID and self._job is not None and (
                self._job.kind == "tool_change"):
            change_left_s = self._job.remaining_s
        if new_status == Status.INVALID and self.status == Status.RUNNING and (
                self._resend is not None or self._queue or change_left_s > 0):
            self.ctx.interrupted = Interrupted(self.activity, self.tool, list(self._queue),
                                               self._resend, change_left_s)
            self._queue, self._resend = [], None
        self._job = None

    # -- helpers ---------------------------------------------------------------------------
    def _start(self, piece: Piece) -> str | None:
        """Prepare and send one command; the reason when the machine cannot do it."""
        ctx = self.ctx
        decision = ctx.decision
        assert decision is not None
        tools = ctx.scenario.tools
        model = ctx.model
        volume = piece.volume
        domain = decision.domain
        assert domain is not None
        if self.tool == "primary":  # the last line: nothing destructive into a tolerance zone
            refused = zone_violation(volume, model, ctx.knowledge.rules.tolerance_zone_m)
            if refused is not None:
                ctx.bus.publish(GuardEvent("tolerance zone", "refused", refused))
                return refused
        standoff = standoff_of(decision, tools.scanner.standoff_m)
        if self.activity == "scan":
            head = (tools.scanner.head_x_m, tools.scanner.head_y_m)
            sweep = volume
            if volume.hi[2] < 0:  # in the pit: the housing keeps off its walls
                sweep = sweep_box(volume, model.site, head, SCAN_WALL_MARGIN_M)
            prepared = ctx.machine.prepare(
                "scanner", sweep, "down",
                (tools.scanner.head_x_m, tools.scanner.head_y_m, standoff), [],
                model.working_regions())
        else:
            free = [*model.working_regions(), domain]
            obstacles = []
            if self.activity == "primary":
                width = ctx.knowledge.rules.tolerance_zone_m
                obstacles = [(o.name, o.envelope, width) for o in model.objects.values()]
            truck = ctx.scenario.truck
            lean = lean_axis(decision, (volume.center[0], volume.center[1]),
                             (truck.x_m, truck.y_m))
            prepared = ctx.machine.prepare(
                self.tool, volume, piece.heading,
                element_for(tools, "secondary" if self.tool == "secondary" else self.activity,
                            decision),
                obstacles, free, lean)
        if isinstance(prepared, Unworkable):
            return (f"{self.tool} cannot work the {decision.region} ({prepared.reason}): "
                    f"{prepared.message}")
        command: Command
        if self.activity == "scan":
            sensors = tuple(s.kind for s in tools.scanner.sensors)
            command = ScanCommand(volume, sensors, volume.hi[2] + standoff,
                                  prepared.duration_s)
        else:
            command = WorkCommand(self.tool, piece.heading, volume,  # type: ignore[arg-type]
                                  prepared.passes)
            if self.activity == "primary":
                ctx.min_planned_clearance_m = min(ctx.min_planned_clearance_m,
                                                  prepared.min_clearance_m)
        ctx.link.send(command)
        self._sent += 1
        self._publish(command, prepared)
        self._job = _Job("command", prepared.duration_s)
        self._current = (piece, command, prepared)
        return None

    def _hold(self, report: Report) -> None:
        """Keep what the halted command left undone, to send again."""
        if self._current is not None:
            self._resend = rest_of(*self._current, report)
        self._current = None

    def _send_rest(self, resend: Resend) -> None:
        """Send the undone rest of a halted command again, the arm moving back first."""
        ctx = self.ctx
        self._resend = None
        command, back = resume_command(ctx.machine, resend)
        if back is not None:
            ctx.publish_motion(back)
            ctx.add_halt_overhead(back.duration_s)  # the way back to the first undone pass
        ctx.link.send(command)
        self._sent += 1
        duration = (command.duration_s if isinstance(command, ScanCommand)
                    else sum(p.duration_s for p in command.passes))
        passes = len(command.passes) if isinstance(command, WorkCommand) else 0
        ctx.bus.publish(CommandEvent.of(self.tool, command, passes, duration, resent=True))
        self._job = _Job("command", duration)

    def _publish(self, command: Command, prepared: Prepared) -> None:
        ctx = self.ctx
        ctx.bus.publish(CommandEvent.of(self.tool, command, len(prepared.passes),
                                        prepared.duration_s))
        t0 = ctx.clock_s
        for motion, work_pass in zip(prepared.motions, prepared.passes, strict=True):
            ctx.publish_motion(motion, t0, swept=work_pass.swept)
            t0 += work_pass.duration_s

    def _receive(self, report: Report) -> None:
        """The communication subgoal: read the reply and update the world model."""
        ctx = self.ctx
        if isinstance(report, ScanReport):
            changes = ctx.model.integrate(report.detections)
            ctx.bus.publish(ReportEvent("scan", tuple(report.faults),
                                        detections=len(report.detections)))
        else:
            changes = ctx.model.integrate(report.exposed, exposed=True)
            strikes = [c for c in report.contacts if c.destructive]
            ctx.bus.publish(ReportEvent("work", tuple(report.faults),
                                        removed_m3=round(report.removed_m3, 6),
                                        contacts=len(report.contacts), strikes=len(strikes),
                                        halted=report.halted))
        ctx.publish_changes(changes)
