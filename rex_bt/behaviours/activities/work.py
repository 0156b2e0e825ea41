"""The two digging activities: primary (the auger) and secondary (the air knife).

They are alike but for their tool, the tolerance zones only the destructive one keeps, and their
evaluation rules.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import ClassVar

from rex_bt.behaviours.activities.base import Activity, element_for
from rex_bt.behaviours.context import RunContext
from rex_bt.interface import DESTRUCTIVE_TOOLS, Command, ToolName, WorkCommand
from rex_bt.knowledge.decisions import Decision
from rex_bt.knowledge.evaluation import Transition
from rex_bt.knowledge.fallbacks import lean_axis
from rex_bt.machine import Prepared, Unworkable
from rex_bt.strategies import Piece
from rex_bt.vocabulary import ActivityName
from rex_bt.world.geometry import Cuboid

ZONE_FACE_SLACK_M = 1e-4  # a cutter on a tolerance zone's face is outside the zone [m]


def sure_cores(ctx: RunContext) -> list[Cuboid]:
    """Where the target certainly is, once uncovered: its bounds less its doubt on every face.

    Only the target's: its section is the probe's close view, its line the work order's. An
    uncovered obstruction's belief may run on past what was seen (a line believed to continue,
    a cable believed as wide as the slit that met it), so it is no sure core.
    """
    target = ctx.model.target
    if target is None or target.status != "exposed":
        return []
    core = target.bounds.inflated(-target.uncertainty_m)
    return [core] if min(core.size) > 0.0 else []


class Dig(Activity):
    """Work the planned domain with a digging tool, piece by piece along the heading."""

    def obstacles(self, ctx: RunContext) -> list[tuple[str, Cuboid, float]]:
        """Known objects the arm keeps its clearance from while working (none by default)."""
        return []

    def prepare(self, ctx: RunContext, tool: ToolName, piece: Piece, decision: Decision,
                also_free: Sequence[Cuboid] = ()) -> Prepared | Unworkable:
        """The tool's passes through the piece, free to move in what is excavated and the domain.

        The element is the mounted tool's (the air knife's when it stands in for the auger);
        the tolerance zones are only the destructive tool's (the risk budget's vacuum on an
        auger layer kept 6 in from a water line was refused: issue 29).
        """
        assert decision.domain is not None
        model, truck = ctx.model, ctx.scenario.truck
        volume = piece.volume
        lean = lean_axis(decision, (volume.center[0], volume.center[1]), (truck.x_m, truck.y_m))
        return ctx.machine.prepare(
            tool, volume, piece.heading,
            element_for(ctx.scenario.tools, tool, decision),
            self.obstacles(ctx) if tool in DESTRUCTIVE_TOOLS else [],
            [*model.working_regions(), decision.domain, *also_free], lean,
            solid=sure_cores(ctx))

    def command(self, ctx: RunContext, tool: ToolName, piece: Piece,
                prepared: Prepared, decision: Decision) -> Command:
        """A work command: the tool's timed passes through the piece."""
        return WorkCommand(tool, piece.heading, piece.volume,
                           prepared.passes)


class Primary(Dig):
    """Primary excavation: the auger clears the bulk, never into a tolerance zone (rule 6)."""

    name: ClassVar[ActivityName] = "primary"

    def decide(self, ctx: RunContext, pending: Decision | None) -> Decision | None:
        """The evaluation's pending primary plan, else the planner's next primary domain."""
        return pending or ctx.knowledge.planner.next_primary(ctx.model)

    def zones(self, ctx: RunContext) -> dict[str, float]:
        """Every known object's tolerance zone (only the destructive tool keeps out of them)."""
        width = ctx.knowledge.rules.tolerance_zone.width_m
        return {o.name: width for o in ctx.model.objects.values()}

    def obstacles(self, ctx: RunContext) -> list[tuple[str, Cuboid, float]]:
        """Every known object, with its tolerance zone (less a hair) as the clearance to keep.

        A command is cut to end on a zone's face, so the cutter working its floor lies on the
        face: that is outside the zone, and the checker's rounding must not refuse it.
        """
        width = ctx.knowledge.rules.tolerance_zone.width_m - ZONE_FACE_SLACK_M
        return [(o.name, o.envelope, width) for o in ctx.model.objects.values()]

    def command(self, ctx: RunContext, tool: ToolName, piece: Piece,
                prepared: Prepared, decision: Decision) -> Command:
        """A work command; the run's smallest planned clearance takes in this one's."""
        ctx.min_planned_clearance_m = min(ctx.min_planned_clearance_m, prepared.min_clearance_m)
        return super().command(ctx, tool, piece, prepared, decision)

    def evaluate(self, ctx: RunContext, decision: Decision | None) -> Transition:
        """Scan again after the top slice; else the next primary, then secondary, work."""
        return ctx.knowledge.after_primary(ctx.model, decision.region if decision else "")


class Secondary(Dig):
    """Secondary excavation: the air knife uncovers the target, touching it harmlessly."""

    name: ClassVar[ActivityName] = "secondary"

    def decide(self, ctx: RunContext, pending: Decision | None) -> Decision | None:
        """The evaluation's pending secondary plan, else the planner's next secondary domain."""
        return pending or ctx.knowledge.planner.next_secondary(ctx.model)

    def evaluate(self, ctx: RunContext, decision: Decision | None) -> Transition:
        """Rules 7 and 8: more secondary work, or stop when the target is exposed."""
        return ctx.knowledge.after_secondary(ctx.model)
