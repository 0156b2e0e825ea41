"""Conditions: which path the last evaluation enabled (the paper's state-transition paths)."""

from __future__ import annotations

from typing import ClassVar

from py_trees.common import Access, Status

from rex_bt.behaviours.base import RexBehaviour
from rex_bt.vocabulary import ActivityName, PathName


class PathEnabled(RexBehaviour):
    """SUCCESS when the enabled path leads to `activity` (paper 3.2.2, outer level)."""

    BLACKBOARD: ClassVar[dict[str, Access]] = {"path": Access.READ}

    def __init__(self, activity: PathName) -> None:
        super().__init__(f"{activity.capitalize()} enabled?")
        self.activity = activity

    def update(self) -> Status:
        """Compare the enabled path with this branch's activity."""
        assert self.blackboard is not None
        path = self.blackboard.path
        # the message is set on both outcomes: one left from a failure would contradict a success
        self.feedback_message = f"path is {path}"
        return Status.SUCCESS if path == self.activity else Status.FAILURE


class Failed(RexBehaviour):
    """SUCCESS when the activity's plan could not be worked: a reason is on the blackboard."""

    BLACKBOARD: ClassVar[dict[str, Access]] = {"failure": Access.READ}

    def __init__(self, activity: ActivityName) -> None:
        super().__init__(f"{activity.capitalize()} failed?")
        self.activity = activity

    def update(self) -> Status:
        """True once a plan, operate or evaluate leaf recorded why it could not go on."""
        assert self.blackboard is not None
        failure = self.blackboard.failure
        if failure is None:
            self.feedback_message = "no failure"
            return Status.FAILURE
        self.feedback_message = str(failure)
        return Status.SUCCESS
