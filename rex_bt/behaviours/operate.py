"""Operate states: long-running leaves that execute the plan through the machine and the ground.

Each tick spends at most `max_tick_s` of simulated time, so a guard above can halt promptly; a
halt (`terminate(INVALID)`) stops the command under way where it is.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from py_trees.common import Access, Status

from rex_bt.behaviours import overdue, risk_budget
from rex_bt.behaviours.base import ActivityLeaf
from rex_bt.behaviours.bench_stretch import probe
from rex_bt.behaviours.benching import Benches
from rex_bt.errors import GroundError
from rex_bt.interface import (
    DESTRUCTIVE_TOOLS,
    Command,
    Report,
    ScanCommand,
    ScanReport,
    ToolName,
    WorkCommand,
    WorkPass,
    WorkReport,
)
from rex_bt.knowledge.fallbacks import Attempt
from rex_bt.machine import Prepared, Unworkable
from rex_bt.record.event_kinds import (
    CommandEvent,
    GuardEvent,
    HaltEvent,
    ReportEvent,
    ToolChangeEvent,
)
from rex_bt.record.results import Strike
from rex_bt.safety.interrupted import (
    Interrupted,
    Resend,
    UnderWay,
    resent_passes,
    resume_command,
    zone_violation,
)
from rex_bt.strategies import Piece
from rex_bt.vocabulary import ActivityName
from rex_bt.world.geometry import Cuboid
from rex_bt.world_model.looks import Look

EPS_S = 1e-9


@dataclass
class _Job:
    """What the machine is doing now: a command under way, or a tool change."""

    kind: str  # "command" or "tool_change"
    remaining_s: float
    timeline: Prepared | None = None  # a command's: what the arm does meanwhile

    def elapsed_s(self) -> float:
        """How far into its command the machine is [s]."""
        return (self.timeline.duration_s if self.timeline else 0.0) - self.remaining_s


def swept_hull(passes: tuple[WorkPass, ...]) -> Cuboid | None:
    """The box holding every pass's swept volume (None without passes)."""
    if not passes:
        return None
    lo = [min(p.swept.lo[k] for p in passes) for k in range(3)]
    hi = [max(p.swept.hi[k] for p in passes) for k in range(3)]
    return Cuboid((lo[0], lo[1], lo[2]), (hi[0], hi[1], hi[2]))


JOINT_AGREEMENT = 1e-3  # the ground's joints may differ this much from the commanded [rad, m]


class Operate(ActivityLeaf):
    """Send each command in turn, let simulated time pass, read the reports."""

    BLACKBOARD: ClassVar[dict[str, Access]] = {
        "failure": Access.WRITE, "attempts": Access.WRITE, "decision": Access.READ,
        "pieces": Access.READ}

    def __init__(self, activity: ActivityName) -> None:
        super().__init__("Operate", activity)
        self.tool: ToolName = self.work.default_tool
        self._queue: list[Piece] = []
        self._job: _Job | None = None
        self._sent = 0
        self._current: UnderWay | None = None  # the command under way, first sent or re-sent
        self._resend: Resend | None = None  # the undone rest of a halted command
        self._scan: ScanCommand | None = None  # the last scan sent (its look, once reported)
        self._over_budget = (0.0, 1.0)  # the last piece over the risk budget: predicted, budget
        self._benches = Benches()  # benches cut where a link grazed the hole (issue 24)
        self._unworkable: Unworkable | None = None  # why the last command could not be worked

    def initialise(self) -> None:
        """Take the planned commands; mount the tool (a change at the rack takes time)."""
        ctx = self.ctx
        self._queue = list(self.board.pieces)
        self._sent = 0
        self._job = None
        self.tool = self.work.tool(ctx)
        self._resend, self._current = None, None
        self._benches = Benches()
        change_left_s = 0.0
        held = ctx.interrupted
        if (held is not None and held.activity == self.activity
                and held.tool not in DESTRUCTIVE_TOOLS and self.tool in DESTRUCTIVE_TOOLS
                and self.activity not in ctx.tool_override):
            self.tool = held.tool  # the risk budget had handed this work to the air knife
        if ctx.interrupted is not None and ctx.interrupted.activity == self.activity:
            self._queue, self._resend = ctx.interrupted.take(self.tool)  # re-entry after a halt
            change_left_s = ctx.interrupted.change_left_s
            ctx.interrupted = None
        change_s = self._mount(self.tool)
        if change_s == 0 and change_left_s > 0:  # the halt broke off this tool change: finish it
            self._job = _Job("tool_change", change_left_s)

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
                bench_tool = self._benches.tool_of(piece)  # a bench names its own tool
                tool = bench_tool or self._tool_for(piece)
                failure = (self._refused_by(tool, piece)
                           if tool != self.tool and bench_tool is None else None)
                if tool != self.tool and failure is None:  # a bench, or the risk budget
                    self.tool = tool
                    self._queue.insert(0, piece)
                    self._mount(tool)
                    continue
                if failure is None:
                    failure = self._start(piece)
                decision = self.board.decision
                assert decision is not None
                if failure is not None and self._unworkable is not None:  # room for the arm?
                    benches = self._benches.widen(ctx, self.activity, decision, piece,
                                                  self._unworkable, self.tool, self._queue,
                                                  probe(ctx, self.work, self.tool, decision))
                    if benches:
                        self._queue[:0] = [*benches, piece]
                        continue
                    if bench_tool is not None:  # a bench that cannot be cut: the retry of
                        continue  # what it was for tells whether the others made room
                    if self._benches.why_not:
                        failure += f"; no bench: {self._benches.why_not}"
                if failure is not None:
                    undone = (piece.volume, *(p.volume for p in self._queue))
                    if self.tool != "scanner":  # what it dug stays dug: an alternative
                        # takes over only the undone rest, so its domain will leave this out
                        worked = [p.volume for p in self.board.pieces if p.volume not in undone]
                        ctx.publish_changes(ctx.model.keep_worked(decision.region, worked))
                    self.fail(Attempt(self.activity, decision.rule, failure, decision, undone))
                    return Status.FAILURE
                continue
            dt = overdue.wait_s(budget, self._job.remaining_s)  # a late report: in steps
            ctx.spend(dt)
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
            if report is None:
                overdue.check(self._job.kind, self._job.remaining_s)
            if report is not None:
                halted = isinstance(report, WorkReport) and report.halted  # the tool failed
                self._stop_machine(self._job, halted)
                self._receive(report)
                if not halted and self._current is not None:
                    self._benches.done(ctx, self._current.piece, self.board.decision.region
                                       if self.board.decision is not None else "")
                self._job = None
                self._check_joints()  # after the report is kept: a fault keeps the model
                if halted:  # hold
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
            current, elapsed_s = self._current, self._job.elapsed_s()
            self._stop_machine(self._job, halted=True)  # the arm stops where its motion is now
            ctx.link.halt()
            report = ctx.link.poll()
            if current is not None:
                ctx.add_halt_overhead(current.redone_s(elapsed_s, report))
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
    def _mount(self, tool: ToolName) -> float:
        """Mount `tool` (a change at the rack takes time, as a job); the change's time [s]."""
        ctx = self.ctx
        before = ctx.machine.tool
        change_s, stowing = ctx.machine.mount(tool)
        if stowing is not None:
            ctx.move_arm(stowing)
        if change_s > 0:
            ctx.bus.publish(ToolChangeEvent(before, tool, round(change_s, 3)))
            self._job = _Job("tool_change", change_s)
        return change_s

    def _tool_for(self, piece: Piece) -> ToolName:
        """The tool for the next command: the activity's, or the air knife over the risk budget."""
        over = risk_budget.over_budget(self.ctx, self.work.tool(self.ctx), piece)
        if over is None:
            return self.work.tool(self.ctx)
        self._over_budget = over
        return risk_budget.safe_tool(self.ctx)

    def _refused_by(self, tool: ToolName, piece: Piece) -> str | None:
        """Why the air knife cannot take over the next piece (None: it can), before the change.

        A change to a tool that then cannot work the piece costs two changes for nothing, once
        per alternative the failure leads to (seed 21's world 98 lost 32 min that way).
        """
        if tool != risk_budget.safe_tool(self.ctx) or self.tool not in DESTRUCTIVE_TOOLS:
            return None
        decision = self.board.decision
        assert decision is not None
        return risk_budget.refused_by(self.ctx, self.activity, self.tool, piece, decision,
                                      self.work, self._over_budget)

    def _start(self, piece: Piece) -> str | None:
        """Prepare and send one command; the reason when the machine cannot do it."""
        ctx = self.ctx
        decision = self.board.decision
        assert decision is not None and decision.domain is not None
        if self.tool in DESTRUCTIVE_TOOLS:  # the last line: nothing destructive into a zone
            zone = ctx.knowledge.rules.tolerance_zone
            refused = zone_violation(piece.volume, ctx.model, zone.width_m)
            if refused is not None:
                ctx.bus.publish(GuardEvent("tolerance zone", "refused", refused))
                return refused
        prepared = self.work.prepare(ctx, self.tool, piece, decision,
                                     self._benches.own_space(piece))
        self._unworkable = prepared if isinstance(prepared, Unworkable) else None
        if isinstance(prepared, Unworkable):
            return (f"{self.tool} cannot work the {decision.region} ({prepared.reason}): "
                    f"{prepared.message}")
        command = self.work.command(ctx, self.tool, piece, prepared, decision)
        if self.tool in DESTRUCTIVE_TOOLS and ctx.risk is not None:  # what it may strike unseen
            ctx.risk.charge(f"{self.tool} command {self._sent + 1} ({decision.region})",
                            swept_hull(prepared.passes) or piece.volume,
                            [o.bounds for o in ctx.model.objects.values()],
                            ctx.model.working_regions(), ctx.model.looks)
        if isinstance(command, ScanCommand):
            self._scan = command
        ctx.link.send(command)
        self._sent += 1
        self._publish(command, prepared)
        self._job = _Job("command", prepared.duration_s, prepared)
        self._current = UnderWay(piece, command, prepared)
        return None

    def _stop_machine(self, job: _Job, halted: bool) -> None:
        """The machine's state after its command: at its end, or where it was halted."""
        if job.timeline is None:
            return
        if halted:
            self.ctx.machine.halt_at(job.timeline, job.elapsed_s())
        else:
            self.ctx.machine.execute(job.timeline)

    def _check_joints(self) -> None:
        """The arm must be where the supervisor believes it: the ground's joint state agrees.

        A ground that cannot tell (None) is taken at its word; a disagreement is a fault, and
        the run halts with the world model and the log kept.
        """
        reported = self.ctx.link.joint_state()
        if reported is None:
            return
        believed = self.ctx.machine.q
        off = float(np.max(np.abs(np.asarray(reported.q) - believed))) if len(
            reported.q) == believed.size else math.inf
        if off > JOINT_AGREEMENT:
            raise GroundError(f"the arm is not where it was commanded: the ground's joints are "
                              f"{off:.4g} off the supervisor's at {reported.t_s:.1f} s")

    def _hold(self, report: Report) -> None:
        """Keep what the halted command left undone, to send again."""
        if self._current is not None:
            self._resend = self._current.rest(report)
        self._current = None

    def _send_rest(self, resend: Resend) -> None:
        """Send the undone rest of a halted command again, the arm moving back first.

        It is then the command under way, as a first send is: a halt during it saves its rest.
        """
        ctx = self.ctx
        self._resend = None
        command, back = resume_command(ctx.machine, resend)
        if isinstance(command, ScanCommand):
            self._scan = command
        back_s = back.duration_s if back is not None else 0.0
        if back is not None:
            ctx.publish_motion(back)
            ctx.add_halt_overhead(back_s)  # the way back to the first undone pass
        ctx.link.send(command)
        self._sent += 1
        duration = (command.duration_s if isinstance(command, ScanCommand)
                    else sum(p.duration_s for p in command.passes))
        ctx.bus.publish(CommandEvent.of(
            self.tool, command,
            len(command.passes) if isinstance(command, WorkCommand) else 0, duration,
            resent=True))
        timeline = ctx.machine.resumed(back, resent_passes(resend, back_s), resend.motions,
                                       np.array(resend.q_start), np.array(resend.q_end))
        self._job = _Job("command", duration, timeline)
        self._current = UnderWay(resend.piece, resend.command, resend.planned(), back_s)

    def _strike(self, contact: Cuboid) -> Strike:
        """The first strike as the supervisor knows it: the command, and what it believed there.

        The runner ends the run on it (`struck`), whatever the rulebook says.
        """
        ctx = self.ctx
        zone = ctx.knowledge.rules.tolerance_zone
        believed = [o for o in ctx.model.objects.values()
                    if o.envelope.inflated(zone.width_m).overlaps(contact)]
        near = min(believed, key=lambda o: o.bounds.distance_to(contact), default=None)
        command = f"{self.tool} command {self._sent} of the {self.activity} work"
        decision = self.board.decision
        if decision is not None:
            command += f" ({decision.region}, rule {decision.rule})"
        return Strike(command, round(ctx.clock_s, 1), contact.as_dict(),
                      near.name if near is not None else "nothing known",
                      near.bounds.as_dict() if near is not None else None)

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
            ctx.model.take_locates(report.locates)
            if self._scan is not None and report.sensors_used:  # a look made, for the risk
                ctx.model.looks = (*ctx.model.looks, Look(
                    self._scan.domain, self._scan.sensor_z_m, report.sensors_used))
            changes = ctx.model.integrate(report.detections)
            ctx.bus.publish(ReportEvent("scan", tuple(report.faults),
                                        detections=len(report.detections)))
        else:
            strikes = [c for c in report.contacts if c.destructive]
            if strikes and ctx.strike is None:  # what was believed there before this report
                ctx.strike = self._strike(strikes[0].region)
            changes = ctx.model.integrate(report.exposed, exposed=True)
            removed = ctx.removed_m3_by_tool
            removed[self.tool] = removed.get(self.tool, 0.0) + report.removed_m3
            ctx.bus.publish(ReportEvent("work", tuple(report.faults),
                                        removed_m3=round(report.removed_m3, 6),
                                        contacts=len(report.contacts), strikes=len(strikes),
                                        halted=report.halted))
        ctx.publish_changes(changes)
