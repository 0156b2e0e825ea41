"""The scan: sweep the sensor array over the planned domain (paper 3.2.2, rule 2)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import ClassVar

from rex_bt.behaviours.activities.base import Activity
from rex_bt.behaviours.context import RunContext
from rex_bt.interface import Command, ScanCommand, ToolName
from rex_bt.knowledge.decisions import Decision
from rex_bt.knowledge.evaluation import Transition
from rex_bt.knowledge.fallbacks import standoff_of
from rex_bt.machine import Prepared, Unworkable
from rex_bt.strategies import Piece
from rex_bt.vocabulary import ActivityName
from rex_bt.world.geometry import Cuboid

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


class Scan(Activity):
    """Scan the planned domain's top face; the world model takes in what the sensors saw."""

    name: ClassVar[ActivityName] = "scan"
    takes_pending: ClassVar[bool] = False  # a scan is planned afresh; a pending plan waits

    def decide(self, ctx: RunContext, pending: Decision | None) -> Decision | None:
        """The planner's next scan domain (a scan never takes an evaluation's pending plan)."""
        return ctx.knowledge.planner.plan_scan(ctx.model, ctx.scenario.tools.scanner.standoff_m)

    def prepare(self, ctx: RunContext, tool: ToolName, piece: Piece, decision: Decision,
                also_free: Sequence[Cuboid] = ()) -> Prepared | Unworkable:
        """The head's sweep of the piece, at the decision's stand-off, clear of the pit walls."""
        scanner, model = ctx.scenario.tools.scanner, ctx.model
        head = (scanner.head_x_m, scanner.head_y_m)
        sweep = piece.volume
        if piece.volume.hi[2] < 0:  # in the pit: the housing keeps off its walls
            sweep = sweep_box(piece.volume, model.site, head, SCAN_WALL_MARGIN_M)
        standoff = standoff_of(decision, scanner.standoff_m)
        return ctx.machine.prepare("scanner", sweep, "down", (*head, standoff), [],
                                   [*model.working_regions(), *also_free])

    def command(self, ctx: RunContext, tool: ToolName, piece: Piece,
                prepared: Prepared, decision: Decision) -> Command:
        """A scan command: the piece, the array's sensors, the array's height while sweeping."""
        scanner = ctx.scenario.tools.scanner
        standoff = standoff_of(decision, scanner.standoff_m)
        sensors = tuple(s.kind for s in scanner.sensors)
        return ScanCommand(piece.volume, sensors, piece.volume.hi[2] + standoff,
                           prepared.duration_s, prepared.passes)

    def work_to_reach(self, ctx: RunContext, undone: tuple[Cuboid, ...], what: str,
                      ) -> tuple[list[Cuboid], str, float] | None:
        """The target, at the scanner's stand-off above the site (a scan looks from above)."""
        top_m = ctx.model.site.hi[2] + ctx.scenario.tools.scanner.standoff_m
        return self._target(ctx, lambda boxes: top_m)

    def evaluate(self, ctx: RunContext, decision: Decision | None) -> Transition:
        """Rule 2: a target known, work it; else scan again, cut a top slice, or stop."""
        return ctx.knowledge.after_scan(ctx.model)
