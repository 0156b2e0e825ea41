"""Plan states: the next operating domain and tool heading, from the knowledge (paper 3.2.2)."""

from __future__ import annotations

from typing import ClassVar

from py_trees.common import Access, Status

from rex_bt.behaviours.base import RexBehaviour
from rex_bt.knowledge.decisions import Decision
from rex_bt.knowledge.fallbacks import Attempt, element_depth_factor
from rex_bt.world.scenario_types import Tools
from rex_bt.world_model import Domain

TOOL_OF = {"scan": "scanner", "primary": "primary", "secondary": "secondary"}


def element_of(tools: Tools, activity: str) -> tuple[float, float, float]:
    """The gross element a tool works without moving the arm [m] (paper 2.4.1)."""
    if activity == "scan":
        s = tools.scanner
        return (s.head_x_m, s.head_y_m, 100.0)  # a scan element is a footprint, any depth
    spec = tools.primary if activity == "primary" else tools.secondary
    return (spec.reach_x_m, spec.reach_y_m, spec.reach_z_m)


def element_for(tools: Tools, activity: str, decision: Decision) -> tuple[float, float, float]:
    """The element a decision's passes use [m]: the tool's, thinner for the plunged lance."""
    element = element_of(tools, activity)
    factor = element_depth_factor(decision)
    return element if factor == 1.0 else (element[0], element[1], element[2] * factor)


class Plan(RexBehaviour):
    """Select the operating domain, decide the tool heading, tell the user; cut it into commands."""

    BLACKBOARD: ClassVar[dict[str, Access]] = {"failure": Access.WRITE,
                                               "attempts": Access.WRITE}

    def __init__(self, activity: str) -> None:
        super().__init__(f"Plan {activity}")
        self.activity = activity

    def _region_with_tool(self, region: str) -> str:
        """The step's region, naming the tool really used when a health rule swapped it in."""
        ctx = self.ctx
        used = ctx.tool_override.get(self.activity)
        planned = TOOL_OF.get(self.activity)
        if used is None or planned is None or used == planned:
            return region
        spec = {"primary": ctx.scenario.tools.primary,
                "secondary": ctx.scenario.tools.secondary}
        failed, doing = (spec[t].kind.replace("_", " ") if t in spec else t
                         for t in (planned, used))
        return f"{region}, by the {doing} ({failed} failed)"

    def update(self) -> Status:
        """Ask the knowledge, then the strategy; FAILURE (with the reason) when there is nothing."""
        ctx = self.ctx
        if ctx.interrupted is not None and ctx.interrupted.activity == self.activity:
            self.feedback_message = "re-entering the halted activity: its plan stands"
            return Status.SUCCESS
        knowledge, model = ctx.knowledge, ctx.model
        decision: Decision | None
        if self.activity == "scan":
            decision = knowledge.planner.plan_scan(model, ctx.scenario.tools.scanner.standoff_m)
        else:
            decision = knowledge.plan(self.activity) or (
                knowledge.planner.next_primary(model) if self.activity == "primary"
                else knowledge.planner.next_secondary(model)
            )
        if decision is None or decision.domain is None:
            self.fail(Attempt(self.activity, f"{self.activity}::plan",
                              f"no {self.activity} domain left to plan"))
            return Status.FAILURE
        ctx.decision = decision
        ctx.publish_changes([model.activate(Domain(
            decision.region, self.activity, decision.domain, decision.heading, "active",
            decision.rule))])
        ctx.add_step(self.activity, self._region_with_tool(decision.region), decision.reason,
                     decision.rule)
        zones: dict[str, float] = {}
        if self.activity == "primary":  # only the destructive tool keeps out of tolerance zones
            zones = {o.name: knowledge.rules.tolerance_zone_m for o in model.objects.values()}
        ctx.pieces = ctx.strategy.commands(
            decision.domain, decision.heading, element_of(ctx.scenario.tools, self.activity),
            model, zones, ctx.tally, scope=decision.region,
        )
        self.feedback_message = f"{decision.region}: {len(ctx.pieces)} command(s)"
        return Status.SUCCESS
