"""The fallback leaves: retry a failed plan with the knowledge's next alternative, or give up."""

from __future__ import annotations

from typing import ClassVar

from py_trees.common import Access, Status

from rex_bt.behaviours.activities import ACTIVITIES
from rex_bt.behaviours.base import RexBehaviour
from rex_bt.knowledge.decisions import Decision
from rex_bt.knowledge.fallbacks import (
    KNOWLEDGE,
    Attempt,
    FallbackView,
    domain_owner,
    episode,
    give_up_reason,
)
from rex_bt.vocabulary import ActivityName
from rex_bt.world_model.objects import Domain
from robot.reach import parking_advice


class RetryWithAlternative(RexBehaviour):
    """Rewrite the failed decision with the next alternative of one kind; FAILURE if it has none.

    Reads the run's failed attempts from the blackboard, asks the knowledge function `kind`
    (`rex_bt.knowledge.fallbacks`) for the next alternative, and leaves it, cut into commands, for
    the operate leaf after it, as a plan leaf does. The alternatives it offers go on the
    blackboard (`alternatives`), so no alternative is offered twice for the same volume.
    """

    BLACKBOARD: ClassVar[dict[str, Access]] = {
        "attempts": Access.READ, "alternatives": Access.WRITE, "decision": Access.WRITE,
        "pieces": Access.WRITE}

    def __init__(self, activity: ActivityName, kind: str, label: str) -> None:
        super().__init__(f"Retry {activity} {label}")
        self.activity = activity
        self.kind = kind

    def update(self) -> Status:
        """Ask the knowledge; SUCCESS with the rewritten decision and its commands, or FAILURE."""
        ctx = self.ctx
        assert self.blackboard is not None
        attempts: tuple[Attempt, ...] = self.blackboard.attempts
        offered: tuple[Decision, ...] = self.blackboard.alternatives
        truck = ctx.scenario.truck
        view = FallbackView(ctx.model, ctx.knowledge.planner, ctx.scenario.tools.scanner.standoff_m,
                            (truck.x_m, truck.y_m), offered)
        decision = KNOWLEDGE[self.kind](attempts, view)
        if decision is None or decision.domain is None:
            self.feedback_message = f"no alternative: {self.kind}"
            return Status.FAILURE
        self.blackboard.alternatives = (*offered, decision)
        self.board.decision = decision
        model = ctx.model
        owner = domain_owner(self.activity, decision)
        ctx.publish_changes([model.activate(Domain(
            decision.region, owner, decision.domain, decision.heading, "active",
            decision.rule))])
        ctx.add_step(decision.activity, decision.region, decision.reason, decision.rule)
        work = ACTIVITIES[decision.activity]  # type: ignore[index]
        self.board.pieces = pieces = work.pieces(ctx, decision)
        self.feedback_message = f"{decision.rule}: {len(pieces)} command(s)"
        return Status.SUCCESS


class DeclareUnreachable(RexBehaviour):
    """The last fallback: no alternative worked; end the run with the reason (and where to park)."""

    BLACKBOARD: ClassVar[dict[str, Access]] = {"path": Access.WRITE, "failure": Access.WRITE,
                                               "attempts": Access.READ}

    def __init__(self, activity: ActivityName) -> None:
        super().__init__(f"{activity.capitalize()} unreachable")
        self.activity = activity

    def update(self) -> Status:
        """Record the outcome and why, and enable the stop path (the stop leaf stows the arm)."""
        ctx = self.ctx
        assert self.blackboard is not None
        attempts: tuple[Attempt, ...] = self.blackboard.attempts
        chain = episode(attempts)
        ctx.outcome = chain[0].outcome if chain else "unreachable"
        default = ctx.failure or f"{self.activity} could not be carried out"
        reason = give_up_reason(attempts, default)
        advice = self._parking(chain)
        ctx.reason = f"{reason}; {advice}" if advice else reason
        self.recover()
        self.enable("stop")
        self.feedback_message = ctx.reason
        return Status.SUCCESS

    def _parking(self, chain: list[Attempt]) -> str:
        """Where the truck would have to park, when the arm could not reach the work."""
        if not any("(unreachable)" in a.failure for a in chain):
            return ""
        first = chain[0]
        work = ACTIVITIES[first.activity]
        what = first.decision.region if first.decision is not None else "work"
        reach = work.work_to_reach(self.ctx, first.undone, what)
        if reach is None:
            return ""
        boxes, what, z = reach
        slew = self.ctx.machine.arm.model.jointPlacements[1].translation
        corners = [(x, y) for b in boxes for x in (b.lo[0], b.hi[0]) for y in (b.lo[1], b.hi[1])]
        far = max(corners, key=lambda p: (p[0] - slew[0]) ** 2 + (p[1] - slew[1]) ** 2)
        advice = parking_advice(self.ctx.machine.arm, work.planned_tool(self.ctx),
                                (far[0], far[1], z))
        return advice.sentence(what) if advice is not None else ""
