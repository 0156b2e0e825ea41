"""Work a halt left undone, kept so the activity can be re-entered without re-planning.

When a guard halts `Operate`, the ground's report says how many passes of the command under way
were done; the rest of that command (`Resend`) and the commands not yet sent stay in
`ctx.interrupted`. On re-entry the arm moves back from where it stopped to the start of the first
undone pass, and the rest is sent again: the soil sees the same passes as in an unbroken run.
A re-sent command is under way like any other (`UnderWay`), so a halt during it saves its rest
again: any number of halts leaves the same passes to the soil.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from rex_bt.interface import (
    Command,
    Report,
    ScanCommand,
    ToolName,
    WorkCommand,
    WorkPass,
    WorkReport,
)
from rex_bt.machine import Machine, Prepared, TimedMotion
from rex_bt.strategies import Piece
from rex_bt.trajectory import then
from rex_bt.vocabulary import ActivityName
from rex_bt.world.geometry import Cuboid
from rex_bt.world_model.model import WorldModel


@dataclass(frozen=True)
class Resend:
    """The undone rest of a halted command, and where the arm must be to carry it on."""

    piece: Piece  # the strategy's piece the command came from
    command: Command  # the undone rest, as planned (without the move back)
    q_start: tuple[float, ...]  # the arm at the start of the first undone pass
    q_end: tuple[float, ...]  # the arm at the end of the command
    passes: tuple[WorkPass, ...]  # the undone passes' timeline (a scan: all its lanes)
    motions: tuple[TimedMotion, ...]  # the arm's recorded motion for each of them

    def planned(self) -> Prepared:
        """The rest as the machine planned it: its passes and motions, without the move back."""
        return Prepared(self.passes, self.motions, sum(p.duration_s for p in self.passes),
                        math.inf, "down", np.array(self.q_end, dtype=float))


@dataclass(frozen=True)
class UnderWay:
    """The command under way, as planned: what a halt saves, whether first sent or sent again."""

    piece: Piece
    command: Command  # without the move back a re-sent command begins with
    planned: Prepared  # its passes and their motions
    back_s: float = 0.0  # the move back the sent command begins with (a re-sent one) [s]

    def rest(self, report: Report | None) -> Resend | None:
        """What is left to send again after its halted `report` (None when nothing is)."""
        return rest_of(self.piece, self.command, self.planned, report)

    def redone_s(self, elapsed_s: float, report: Report | None) -> float:
        """The overhead [s] of a halt `elapsed_s` into the sent command (see `redone_s`)."""
        return redone_s(self.command, elapsed_s, report, self.back_s)


@dataclass
class Interrupted:
    """An activity halted mid-way: its undone rest of a command and its commands not yet sent."""

    activity: ActivityName
    tool: ToolName
    queue: list[Piece] = field(default_factory=list)
    resend: Resend | None = None
    change_left_s: float = 0.0  # the rest of a tool change the halt broke off [s]

    def take(self, tool: ToolName) -> tuple[list[Piece], Resend | None]:
        """The work to carry on with `tool`; another tool re-plans the whole halted piece."""
        if self.resend is not None and tool != self.tool:
            return [self.resend.piece, *self.queue], None
        return list(self.queue), self.resend


def rest_of(piece: Piece, command: Command, prepared: Prepared,
            report: Report | None) -> Resend | None:
    """What is left of `command` after its halted `report` (None when nothing is left)."""
    if not prepared.motions:
        return None
    q_end = tuple(float(v) for v in prepared.q_end)  # exact: the recorded samples are rounded
    if isinstance(command, ScanCommand):  # a halted scan saw nothing: sweep it again
        return Resend(piece, command, tuple(prepared.motions[0].q[0]), q_end, prepared.passes,
                      prepared.motions)
    done = report.passes_done if isinstance(report, WorkReport) else 0
    if done >= len(command.passes):
        return None
    rest = WorkCommand(command.tool, command.heading, command.volume, command.passes[done:])
    return Resend(piece, rest, tuple(prepared.motions[done].q[0]), q_end,
                  prepared.passes[done:], prepared.motions[done:])


def redone_s(command: Command, elapsed_s: float, report: Report | None,
             back_s: float = 0.0) -> float:
    """Time [s] a halt `elapsed_s` into `command` costs: its broken pass, worked again.

    The ground credits a pass only when it is done (its report counts them), so everything after
    the last whole pass is done again on resume; a halted scan is swept again from its start.
    A re-sent command begins with a move back of `back_s` [s], counted as overhead when it was
    sent: a halt during that move takes back the part of it that was never spent (negative).
    """
    done = report.passes_done if isinstance(report, WorkReport) else 0
    if isinstance(command, ScanCommand) or done == 0:
        return elapsed_s - back_s
    whole_s = back_s + sum(p.duration_s for p in command.passes[:done])
    return max(elapsed_s - whole_s, 0.0)


def resume_command(machine: Machine, resend: Resend) -> tuple[Command, TimedMotion | None]:
    """The command to send again: its first pass starts with the move back from where the arm is.

    Only plans: the machine's state changes as the command runs (`Machine.execute`/`halt_at`).
    """
    back = machine.joint_move(np.array(resend.q_start))
    extra = back.duration_s if back is not None else 0.0
    command = resend.command
    if isinstance(command, ScanCommand):
        return ScanCommand(command.domain, command.sensors, command.sensor_z_m,
                           command.duration_s + extra, _after(command.passes, extra, back)), back
    return WorkCommand(command.tool, command.heading, command.volume,
                       _after(command.passes, extra, back)), back


def resent_passes(resend: Resend, back_s: float) -> tuple[WorkPass, ...]:
    """The timeline of the re-sent rest: its undone passes, the first after the move back."""
    return _after(resend.passes, back_s)


def _after(passes: tuple[WorkPass, ...], back_s: float,
           back: TimedMotion | None = None) -> tuple[WorkPass, ...]:
    """The passes with the way back before the first: its time, and its motion when known."""
    if not passes:
        return passes
    head = passes[0]
    motion = head.motion
    if back is not None and motion is not None:
        motion = then(back, motion)
    return (WorkPass(head.swept, head.duration_s + back_s, motion), *passes[1:])


def zone_violation(volume: Cuboid, model: WorldModel, width_m: float) -> str | None:
    """The last line: why a destructive command's volume may not be sent (None when it may)."""
    for name, obj in sorted(model.objects.items()):
        common = volume.intersection(obj.envelope.inflated(width_m))
        if common is not None:
            return (f"refused: the primary command {volume.as_dict()} enters {name}'s "
                    f"{width_m:.3f} m tolerance zone by {common.volume:.2e} m3")
    return None
