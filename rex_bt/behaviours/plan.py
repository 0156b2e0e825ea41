"""Plan states: the next operating domain and tool heading, from the knowledge (paper 3.2.2)."""

from __future__ import annotations

from typing import ClassVar

from py_trees.common import Access, Status

from rex_bt.behaviours.base import ActivityLeaf
from rex_bt.knowledge.decisions import Decision
from rex_bt.knowledge.fallbacks import Attempt
from rex_bt.vocabulary import ActivityName
from rex_bt.world_model.objects import Domain
from robot.tools.registry import label_of


class Plan(ActivityLeaf):
    """Select the operating domain, decide the tool heading, tell the user; cut it into commands."""

    BLACKBOARD: ClassVar[dict[str, Access]] = {
        "failure": Access.WRITE, "attempts": Access.WRITE, "pending": Access.WRITE,
        "decision": Access.WRITE, "pieces": Access.WRITE}

    def __init__(self, activity: ActivityName) -> None:
        super().__init__("Plan", activity)

    def _region_with_tool(self, region: str) -> str:
        """The step's region, naming the tool really used when a health rule swapped it in."""
        ctx = self.ctx
        used, planned = self.work.tool(ctx), self.work.planned_tool(ctx)
        if used == planned:  # the rulebook's own choice of tool is named too (issue 23)
            default = used == self.work.default_tool
            return region if default else f"{region}, by the {label_of(used)}"
        spec = ctx.scenario.tools.excavators()
        failed, doing = (spec[t].kind.replace("_", " ") if t in spec else t
                         for t in (planned, used))
        return f"{region}, by the {doing} ({failed} failed)"

    def _take_pending(self) -> Decision | None:
        """The plan the last evaluation left for this activity (taken off the blackboard).

        A plan leaf that plans afresh (the scan) leaves it there for the activity it is for.
        """
        if not self.work.takes_pending:
            return None
        pending: Decision | None = self.board.pending
        self.board.pending = None
        return pending if pending is not None and pending.activity == self.activity else None

    def update(self) -> Status:
        """Ask the knowledge, then the strategy; FAILURE (with the reason) when there is nothing."""
        ctx = self.ctx
        if ctx.interrupted is not None and ctx.interrupted.activity == self.activity:
            self.feedback_message = "re-entering the halted activity: its plan stands"
            return Status.SUCCESS
        decision = self.work.decide(ctx, self._take_pending())
        if decision is None or decision.domain is None:
            self.fail(Attempt(self.activity, f"{self.activity}::plan",
                              f"no {self.activity} domain left to plan"))
            return Status.FAILURE
        board = self.board
        board.decision = decision
        ctx.publish_changes([ctx.model.activate(Domain(
            decision.region, self.activity, decision.domain, decision.heading, "active",
            decision.rule))])
        ctx.add_step(self.activity, self._region_with_tool(decision.region), decision.reason,
                     decision.rule)
        board.pieces = pieces = self.work.pieces(ctx, decision)
        self.feedback_message = f"{decision.region}: {len(pieces)} command(s)"
        return Status.SUCCESS
