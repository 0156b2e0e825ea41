"""Evaluate states: complete the domain, update the world model, enable the next path."""

from __future__ import annotations

from typing import ClassVar

from py_trees.common import Access, Status

from rex_bt.behaviours.base import ActivityLeaf
from rex_bt.knowledge.fallbacks import FALLBACK, Attempt
from rex_bt.record.event_kinds import TransitionEvent
from rex_bt.vocabulary import ActivityName

# An evaluation that gives up hands the verdict to the fallbacks of this activity first.
GIVE_UP: dict[str, ActivityName] = {"unreachable": "secondary", "not_found": "scan"}


class Evaluate(ActivityLeaf):
    """Decide the next activity from the knowledge's evaluation rules (paper 3.2.3)."""

    BLACKBOARD: ClassVar[dict[str, Access]] = {
        "path": Access.WRITE, "failure": Access.WRITE, "attempts": Access.WRITE,
        "decision": Access.READ, "pending": Access.WRITE}

    def __init__(self, activity: ActivityName) -> None:
        super().__init__("Evaluate", activity)

    def update(self) -> Status:
        """The operating domain becomes a working domain; the rules pick the next path.

        A verdict of `unreachable` or `not_found` goes to the fallbacks first (of the secondary,
        which may trench, or of the scan, which may look closer); they end the run if they can
        offer nothing.
        """
        ctx = self.ctx
        self.recover()
        decision = self.board.decision
        change = ctx.model.complete_operating()
        if change is not None:
            ctx.publish_changes([change])
        transition = self.work.evaluate(ctx, decision)
        ctx.publish_changes(ctx.knowledge.take_changes())
        if ctx.knowledge.pending is not None:  # the rules planned ahead: hand it to the plan leaf
            self.board.pending, ctx.knowledge.pending = ctx.knowledge.pending, None
        fallback = GIVE_UP.get(transition.outcome) if transition.outcome else None
        if fallback is not None:
            # after an alternative of this activity, the verdict is that alternative's failure
            rule = transition.rule
            if (fallback == self.activity and decision is not None
                    and decision.rule.startswith(FALLBACK)):
                rule = decision.rule
            self.fail(Attempt(fallback, rule, transition.reason,
                              outcome=transition.outcome or "unreachable"))
            self.enable(fallback)
        else:
            self.enable(transition.path)
        if transition.outcome is not None and fallback is None:
            ctx.outcome, ctx.reason = transition.outcome, transition.reason
        ctx.bus.publish(TransitionEvent(transition.path, transition.rule, transition.reason))
        self.feedback_message = f"next: {transition.path} ({transition.rule})"
        return Status.SUCCESS
