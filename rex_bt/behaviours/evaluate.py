"""Evaluate states: complete the domain, update the world model, enable the next path."""

from __future__ import annotations

from typing import ClassVar

from py_trees.common import Access, Status

from rex_bt.behaviours.base import RexBehaviour


class Evaluate(RexBehaviour):
    """Decide the next activity from the knowledge's evaluation rules (paper 3.2.3)."""

    BLACKBOARD: ClassVar[dict[str, Access]] = {"path": Access.WRITE}

    def __init__(self, activity: str) -> None:
        super().__init__(f"Evaluate {activity}")
        self.activity = activity

    def update(self) -> Status:
        """The operating domain becomes a working domain; the rules pick the next path."""
        ctx = self.ctx
        decision = ctx.decision
        change = ctx.model.complete_operating()
        if change is not None:
            ctx.publish_changes([change])
        knowledge, model = ctx.knowledge, ctx.model
        if self.activity == "scan":
            transition = knowledge.after_scan(model)
        elif self.activity == "primary":
            transition = knowledge.after_primary(model, decision.region if decision else "")
        else:
            transition = knowledge.after_secondary(model)
        self.enable(transition.path)
        if transition.outcome is not None:
            ctx.outcome, ctx.reason = transition.outcome, transition.reason
        ctx.bus.emit("transition", path=transition.path, rule=transition.rule,
                     reason=transition.reason)
        self.feedback_message = f"next: {transition.path} ({transition.rule})"
        return Status.SUCCESS
