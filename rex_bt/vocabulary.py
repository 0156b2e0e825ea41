"""The supervisor's words, as types: activities, the paths between them, and the planned tools.

Literal types, not enums: the values are the plain strings the listing, the JSON, the events and
the state files have always held, so nothing at a boundary changes (a state file's dataclass
fields are checked against these Literals when it is loaded).
"""

from __future__ import annotations

from collections.abc import Collection
from typing import Final, Literal, TypeGuard, cast

from rex_bt.interface import ToolName
from robot.tools.registry import DEFAULT_TOOL_OF

ActivityName = Literal["scan", "primary", "secondary"]  # the activities that work the site
# the enabled path (paper 3.2.2): an activity, or the one-shot steps around them ("done": the
# runner's mark that the stop step ran)
PathName = Literal["start", "preplan", "scan", "primary", "secondary", "stop", "done"]
DecisionActivity = Literal["scan", "primary", "secondary", "stop"]  # what a decision is for
# a verdict the rules reach
TransitionOutcome = Literal["exposed", "not_found", "unreachable", "ambiguous"]

# the tool each activity plans for, by default (the registry's; a rule may swap the secondary's)
TOOL_OF: Final[dict[ActivityName, ToolName]] = {
    cast(ActivityName, a): t for a, t in DEFAULT_TOOL_OF.items()}
WORK_ACTIVITIES: Final[tuple[ActivityName, ...]] = tuple(TOOL_OF)


def tool_of(activity: ActivityName, non_destructive: str, carried: Collection[str]) -> ToolName:
    """The tool an activity plans for.

    Args:
        activity: the working activity.
        non_destructive: the rulebook's tool for secondary work
            (`keyhole.non_destructive_tool`).
        carried: the excavating tools on the truck.

    Returns:
        The registry's default tool of `activity`; for secondary work, the rulebook's
        non-destructive tool when the truck carries it (else the air knife).
    """
    if activity == "secondary" and non_destructive in carried:
        return cast(ToolName, non_destructive)
    return TOOL_OF[activity]


def is_activity(path: str) -> TypeGuard[ActivityName]:
    """Tell whether a path leads to a working activity (one with a planned tool)."""
    return path in TOOL_OF
