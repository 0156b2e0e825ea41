"""What every working activity is: its plan, zones, element, commands and evaluation.

One object per activity (scan, primary, secondary) owns everything that differs between them, so
the Plan, Operate and Evaluate leaves are generic: they ask `ACTIVITIES[name]` and never switch
on the activity's name. The objects hold no state (the run's state is the `RunContext`).
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable, Sequence
from typing import ClassVar

from rex_bt.behaviours.context import RunContext
from rex_bt.interface import Command, ToolName
from rex_bt.knowledge.decisions import Decision
from rex_bt.knowledge.evaluation import Transition
from rex_bt.knowledge.fallbacks import element_depth_factor
from rex_bt.machine import Prepared, Unworkable
from rex_bt.strategies import Piece
from rex_bt.vocabulary import TOOL_OF, ActivityName, tool_of
from rex_bt.world.geometry import Cuboid
from rex_bt.world.scenario_types import Tools

Element = tuple[float, float, float]  # a tool's gross element: x, y, depth [m]


def element_of(tools: Tools, tool: ToolName) -> Element:
    """The gross element a tool works without moving the arm [m] (paper 2.4.1)."""
    if tool == "scanner":
        s = tools.scanner
        return (s.head_x_m, s.head_y_m, 100.0)  # a scan element is a footprint, any depth
    spec = tools.excavator(tool)
    if spec is None:
        raise ValueError(f"the truck carries no {tool!r}: its tools are scanner, "
                         f"{', '.join(tools.excavators())}")
    return (spec.reach_x_m, spec.reach_y_m, spec.reach_z_m)


def element_for(tools: Tools, tool: ToolName, decision: Decision) -> Element:
    """The element a decision's passes use [m]: the tool's, thinner for the plunged lance."""
    element = element_of(tools, tool)
    factor = element_depth_factor(decision)
    return element if factor == 1.0 else (element[0], element[1], element[2] * factor)


class Activity(ABC):
    """A working activity of the paper's state-transition diagram (its Figure 2-2)."""

    name: ClassVar[ActivityName]
    takes_pending: ClassVar[bool] = True  # plans from what the last evaluation left for it

    @property
    def default_tool(self) -> ToolName:
        """The registry's tool for this activity (`TOOL_OF`), whatever the rulebook says."""
        return TOOL_OF[self.name]

    def planned_tool(self, ctx: RunContext) -> ToolName:
        """The tool this activity plans for: the rulebook's choice among the truck's tools.

        A health rule may swap in another (`tool`).
        """
        return tool_of(self.name, ctx.knowledge.rules.keyhole.non_destructive_tool,
                       ctx.scenario.tools.excavators())

    def tool(self, ctx: RunContext) -> ToolName:
        """The tool that works this activity now (`ctx.tool_override`, else the planned one)."""
        return ctx.tool_override.get(self.name, self.planned_tool(ctx))

    @abstractmethod
    def decide(self, ctx: RunContext, pending: Decision | None) -> Decision | None:
        """The next operating domain and heading (None: nothing left to plan).

        Args:
            ctx: the run.
            pending: the decision the last evaluation left for this activity, if any.
        """

    def zones(self, ctx: RunContext) -> dict[str, float]:
        """Known object -> tolerance zone width [m] this activity's commands keep out of."""
        return {}

    def pieces(self, ctx: RunContext, decision: Decision) -> list[Piece]:
        """The decision cut into commands by the run's strategy, with the planned tool's element.

        Each piece is clipped to the site and kept out of this activity's tolerance zones.
        """
        assert decision.domain is not None
        return ctx.strategy.commands(
            decision.domain, decision.heading,
            element_for(ctx.scenario.tools, self.planned_tool(ctx), decision),
            ctx.model, self.zones(ctx), ctx.tally, scope=decision.region,
        )

    @abstractmethod
    def prepare(self, ctx: RunContext, tool: ToolName, piece: Piece, decision: Decision,
                also_free: Sequence[Cuboid] = ()) -> Prepared | Unworkable:
        """The machine's passes and motions for one piece, with `tool` mounted.

        `also_free` is more space the tool may move in below the ground, as in the domain:
        a bench's own volume, which lies outside the domain and is dug pass by pass.
        """

    @abstractmethod
    def command(self, ctx: RunContext, tool: ToolName, piece: Piece,
                prepared: Prepared, decision: Decision) -> Command:
        """The command to send for a prepared piece."""

    def work_to_reach(self, ctx: RunContext, undone: tuple[Cuboid, ...], what: str,
                      ) -> tuple[list[Cuboid], str, float] | None:
        """What the arm failed to reach, named, and the tool's height there [m].

        The undone volumes at their floor; with none, the target (None when none is known).
        """
        if not undone:
            return self._target(ctx, lambda boxes: min(b.lo[2] for b in boxes))
        return list(undone), what, min(b.lo[2] for b in undone)

    @staticmethod
    def _target(ctx: RunContext, height_m: Callable[[list[Cuboid]], float],
                ) -> tuple[list[Cuboid], str, float] | None:
        """The known (or suspected) target inside the site, at `height_m` of it."""
        model = ctx.model
        target = model.target or model.suspected_target
        if target is None:
            return None
        boxes = [target.bounds.intersection(model.site) or target.bounds]
        return boxes, "target", height_m(boxes)

    @abstractmethod
    def evaluate(self, ctx: RunContext, decision: Decision | None) -> Transition:
        """The knowledge's verdict after the activity's commands (paper 3.2.3)."""
