"""The supervisor's words, as types: activities, the paths between them, and the planned tools.

Literal types, not enums: the values are the plain strings the listing, the JSON, the events and
the state files have always held, so nothing at a boundary changes (a state file's dataclass
fields are checked against these Literals when it is loaded).
"""

from __future__ import annotations

from typing import Final, Literal, TypeGuard

from rex_bt.interface import ToolName

ActivityName = Literal["scan", "primary", "secondary"]  # the activities that work the site
# the enabled path (paper 3.2.2): an activity, or the one-shot steps around them ("done": the
# runner's mark that the stop step ran)
PathName = Literal["start", "preplan", "scan", "primary", "secondary", "stop", "done"]
DecisionActivity = Literal["scan", "primary", "secondary", "stop"]  # what a decision is for
# a verdict the rules reach
TransitionOutcome = Literal["exposed", "not_found", "unreachable", "ambiguous"]

TOOL_OF: Final[dict[ActivityName, ToolName]] = {
    "scan": "scanner", "primary": "primary", "secondary": "secondary"}
WORK_ACTIVITIES: Final[tuple[ActivityName, ...]] = ("scan", "primary", "secondary")


def is_activity(path: str) -> TypeGuard[ActivityName]:
    """Tell whether a path leads to a working activity (one with a planned tool)."""
    return path in TOOL_OF
