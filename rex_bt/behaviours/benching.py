"""The operate leaf's benches (issue 24): when a link grazes the hole, widen its top and retry.

A command the machine cannot work because an arm link other than the cutting zone met the soil
(`Unworkable.grazes`) is not failed at once: the knowledge's planning step
(`knowledge.openings.plan_bench`) turns the failure's geometry into a bench, which goes ahead of
the command in the queue, and the command is tried again with the bench dug. A bench is kept as
worked space once its command has run (`WorldModel.keep_worked`), so the retry plans in it.
The rulebook's `openings` section switches this on and bounds it.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

from rex_bt.behaviours.activities.base import element_of
from rex_bt.behaviours.bench_stretch import stretch_grazes
from rex_bt.behaviours.context import RunContext
from rex_bt.interface import DESTRUCTIVE_TOOLS, ToolName
from rex_bt.knowledge.decisions import Decision
from rex_bt.knowledge.openings import BENCH_RULE, Bench, plan_bench
from rex_bt.machine import Unworkable, to_cuboid
from rex_bt.safety.interrupted import zone_violation
from rex_bt.strategies import Piece
from rex_bt.vocabulary import ActivityName
from rex_bt.world.geometry import Cuboid
from robot.graze import Graze


def _hull(boxes: list[Cuboid]) -> Cuboid:
    lo = tuple(min(b.lo[k] for b in boxes) for k in range(3))
    hi = tuple(max(b.hi[k] for b in boxes) for k in range(3))
    return Cuboid((lo[0], lo[1], lo[2]), (hi[0], hi[1], hi[2]))


class Benches:
    """The benches one operate leaf added: their tools, and how many each command has had."""

    def __init__(self) -> None:
        self.tools: dict[Piece, ToolName] = {}  # a bench's piece -> the tool that cuts it
        self.tried: dict[Cuboid, int] = {}  # a command's volume -> benches cut for it
        self.why_not = ""  # why the last graze got no bench (added to the failure)

    def own_space(self, piece: Piece) -> tuple[Cuboid, ...]:
        """Space the tool may move in for this piece beyond the domain: a bench's own volume."""
        return (piece.volume,) if piece in self.tools else ()

    def tool_of(self, piece: Piece) -> ToolName | None:
        """The tool that cuts this piece when it is a bench (None: the activity's)."""
        return self.tools.get(piece)

    def widen(self, ctx: RunContext, activity: ActivityName, decision: Decision, piece: Piece,
              failed: Unworkable, mounted: ToolName, ahead: Sequence[Piece] = (),
              probe: Callable[[Piece], Unworkable | None] | None = None) -> list[Piece]:
        """The benches to cut before `piece` is tried again, or none (`why_not` says why).

        With `probe` (plans a piece, the arm left as it was), each bench serves the stretch:
        `piece` and the deepest of the pieces `ahead` in its hole (`bench_stretch`); a side
        whose bench for the stretch may not be cut gets the one for `piece` alone.
        """
        self.why_not = ""
        rules = ctx.knowledge.rules
        if not rules.openings.widen or decision.domain is None or mounted == "scanner":
            return []
        if not failed.grazes:  # searched only now: the one failure that may use it
            return []
        if self.tried.get(piece.volume, 0) >= rules.openings.max_benches:
            self.why_not = f"{rules.openings.max_benches} benches did not make room"
            return []
        cap = rules.openings.max_per_domain
        if cap and len(self.tools) >= cap:
            self.why_not = f"the domain has had {cap} benches (openings.max_per_domain)"
            return []
        opening = _hull([decision.domain, piece.volume])
        own = {g.side: g for g in failed.grazes}
        grazes = failed.grazes if probe is None else stretch_grazes(
            piece, failed, [p for p in ahead if p not in self.tools], probe)
        benches: list[Bench] = []
        for graze in grazes:
            bench = self._bench(ctx, graze, opening, mounted)
            if isinstance(bench, str) and own.get(graze.side, graze) is not graze:
                bench = self._bench(ctx, own[graze.side], opening, mounted)  # the piece's own
            if isinstance(bench, str):  # others may still make room: the retry will tell
                self.why_not = bench
                continue
            benches.append(bench)
        if not benches:
            return []
        # a bench within one cut or queued already (or the failed bench itself), to its
        # margin, cannot make more room than that one does: benching cannot help this failure
        slack = rules.openings.margin_m
        fresh = [b for b in benches if not any(c.volume.contains(b.volume, slack)
                                               for c in (piece, *self.tools))]
        if not fresh:
            self.why_not = ("benching cannot help: the soil in the way is what the benches "
                            "cut for it take")
            return []
        benches = fresh[:cap - len(self.tools)] if cap else fresh
        self.tried[piece.volume] = self.tried.get(piece.volume, 0) + 1
        pieces = []
        for bench in benches:
            cut = Piece(bench.volume, "down")
            self.tools[cut] = bench.tool
            ctx.add_step(activity, decision.region, bench.reason, BENCH_RULE)
            ctx.benches += 1
            pieces.append(cut)
        return pieces

    @staticmethod
    def _bench(ctx: RunContext, graze: Graze, opening: Cuboid, mounted: ToolName) -> Bench | str:
        """One bench, cut by the air knife where the auger would enter a tolerance zone."""
        rules, soil, site = ctx.knowledge.rules, to_cuboid(graze.soil), ctx.model.site
        tools = ctx.scenario.tools

        def plan(in_zone: bool) -> Bench | str:
            tool = "secondary" if in_zone or mounted not in DESTRUCTIVE_TOOLS else mounted
            cut = element_of(tools, tool)
            return plan_bench(graze.link, soil, opening, site, rules, mounted, in_zone,
                              graze.side, (cut[0], cut[1]))

        bench = plan(False)
        if isinstance(bench, Bench) and bench.tool in DESTRUCTIVE_TOOLS and zone_violation(
                bench.volume, ctx.model, rules.tolerance_zone.width_m) is not None:
            bench = plan(True)
        return bench

    def done(self, ctx: RunContext, piece: Piece, region: str) -> None:
        """A bench's command ran: its volume is dug space from now on."""
        if piece in self.tools:
            ctx.publish_changes(ctx.model.keep_worked(f"{region} bench", [piece.volume]))
