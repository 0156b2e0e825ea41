"""The base of every REX leaf: a light `__init__`, the run context bound in `setup()`."""

from __future__ import annotations

from typing import Any, ClassVar

import py_trees
from py_trees.common import Access

from rex_bt.behaviours.activities import ACTIVITIES
from rex_bt.behaviours.context import RunContext
from rex_bt.knowledge.fallbacks import Attempt
from rex_bt.quiet_leaf import QuietLeaf
from rex_bt.record.event_kinds import BlackboardEvent
from rex_bt.vocabulary import ActivityName, PathName


class RexBehaviour(QuietLeaf):
    """A leaf that reads and writes the run context (bound at `setup`, so trees render offline).

    The enabled path lives on the blackboard, in the run's own namespace; a leaf registers the
    keys it uses with their access in `BLACKBOARD`.
    """

    BLACKBOARD: ClassVar[dict[str, Access]] = {}

    def __init__(self, name: str) -> None:
        super().__init__(name)
        self._ctx: RunContext | None = None
        self.blackboard: py_trees.blackboard.Client | None = None

    def setup(self, **kwargs: Any) -> None:
        """Bind the run's context (`tree.setup(context=...)`)."""
        context = kwargs.get("context")
        if not isinstance(context, RunContext):
            raise TypeError(f"{self.name}: setup needs context=RunContext, got {type(context)}")
        self._ctx = context
        if self.BLACKBOARD:
            self.blackboard = self.attach_blackboard_client(
                name=self.name, namespace=context.blackboard_ns)
            for key, access in self.BLACKBOARD.items():
                self.blackboard.register_key(key=key, access=access)

    def enable(self, activity: PathName) -> None:
        """Enable the path to `activity` (a registered WRITE of `path`)."""
        assert self.blackboard is not None, f"{self.name} has no blackboard access"
        self.blackboard.path = activity
        self.ctx.bus.publish(BlackboardEvent(f"{self.ctx.blackboard_ns}/path", activity,
                                             self.name))

    def fail(self, attempt: Attempt) -> None:
        """Record why a plan cannot be worked (registered WRITEs of `failure` and `attempts`)."""
        assert self.blackboard is not None, f"{self.name} has no blackboard access"
        self.blackboard.failure = attempt.failure
        self.blackboard.attempts = (*self.blackboard.attempts, attempt)
        self.feedback_message = attempt.failure
        self.ctx.bus.publish(BlackboardEvent(f"{self.ctx.blackboard_ns}/failure",
                                             attempt.failure, self.name, attempt.rule))

    def recover(self) -> None:
        """The activity goes on: clear the failure, if one was recorded (a registered WRITE)."""
        assert self.blackboard is not None, f"{self.name} has no blackboard access"
        if self.blackboard.failure is not None:
            self.blackboard.failure = None
            self.ctx.bus.publish(BlackboardEvent(f"{self.ctx.blackboard_ns}/failure", None,
                                                 self.name))

    @property
    def board(self) -> py_trees.blackboard.Client:
        """The blackboard client of this leaf (the keys in `BLACKBOARD`, with their access)."""
        assert self.blackboard is not None, f"{self.name} has no blackboard access"
        return self.blackboard

    @property
    def ctx(self) -> RunContext:
        """The run context; only valid after `setup`."""
        if self._ctx is None:
            raise RuntimeError(f"{self.name}: ticked before setup()")
        return self._ctx


class ActivityLeaf(RexBehaviour):
    """A leaf of one working activity (`Plan scan`, `Operate primary`...): its object in `work`."""

    def __init__(self, verb: str, activity: ActivityName) -> None:
        super().__init__(f"{verb} {activity}")
        self.activity = activity
        self.work = ACTIVITIES[activity]
