"""Work a halt left undone, kept so the activity can be re-entered without re-planning.

When a guard halts `Operate`, the ground's report says how many passes of the command under way
were done; the rest of that command (`Resend`) and the commands not yet sent stay in
`ctx.interrupted`. On re-entry the arm moves back from where it stopped to the start of the first
undone pass, and the rest is sent again: the soil sees the same passes as in an unbroken run.
"""

from __future__ import annotations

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
from rex_bt.knowledge.vocabulary import ActivityName
from rex_bt.machine import Machine, Prepared, TimedMotion
from rex_bt.strategies import Piece
from rex_bt.world.geometry import Cuboid
from rex_bt.world_model import WorldModel


@dataclass(frozen=True)
class Resend:
    """The undone rest of a halted command, and where the arm must be to carry it on."""

    piece: Piece  # the strategy's piece the command came from
    command: Command
    q_start: tuple[float, ...]  # the arm at the start of the first undone pass
    q_end: tuple[float, ...]  # the arm at the end of the command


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
        return Resend(piece, command, tuple(prepared.motions[0].q[0]), q_end)
    done = report.passes_done if isinstance(report, WorkReport) else 0
    if done >= len(command.passes):
        return None
    rest = WorkCommand(command.tool, command.heading, command.volume, command.passes[done:])
    return Resend(piece, rest, tuple(prepared.motions[done].q[0]), q_end)


def redone_s(command: Command, elapsed_s: float, report: Report | None) -> float:
    """Time [s] of a command halted `elapsed_s` in that will be worked again (its broken pass).

    The ground credits a pass only when it is done (its report counts them), so everything after
    the last whole pass is done again on resume; a halted scan is swept again from its start.
    """
    if isinstance(command, ScanCommand):
        return elapsed_s
    done = report.passes_done if isinstance(report, WorkReport) else 0
    whole_s = sum(p.duration_s for p in command.passes[:done])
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
                           command.duration_s + extra), back
    first = WorkPass(command.passes[0].swept, command.passes[0].duration_s + extra)
    return WorkCommand(command.tool, command.heading, command.volume,
                       (first, *command.passes[1:])), back


def zone_violation(volume: Cuboid, model: WorldModel, width_m: float) -> str | None:
    """The last line: why a destructive command's volume may not be sent (None when it may)."""
    for name, obj in sorted(model.objects.items()):
        common = volume.intersection(obj.envelope.inflated(width_m))
        if common is not None:
            return (f"refused: the primary command {volume.as_dict()} enters {name}'s "
                    f"{width_m:.3f} m tolerance zone by {common.volume:.2e} m3")
    return None
