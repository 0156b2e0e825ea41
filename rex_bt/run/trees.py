"""The paper's state-transition diagram (its Figure 2-2) as a py_trees tree.

    REX (sequence, reactive)
    ├── Safety guards (sequence, reactive): re-checked every tick; a failure halts the mission
    └── Monitor/Controller (selector, reactive): the branch whose path the last evaluation enabled
        ├── Stop
        ├── Secondary / Primary / Scan (selector, reactive)
        │   ├── activity: [enabled? -> not failed? -> plan -> operate -> evaluate]
        │   └── fallbacks: [enabled? -> failed? -> alternatives], where the alternatives are a
        │       selector with memory: each [retry with alternative -> operate -> evaluate], in the
        │       order `knowledge.fallbacks.ALTERNATIVES` gives, and last `unreachable`
        ├── Preplan
        └── Start

Evaluate leaves enable the next path, as the paper's evaluation states do. A plan that cannot be
worked (or an evaluation that gives up) records why on the blackboard (`failure`, `attempts`);
while it is there the activity's own branch stands aside and its fallbacks run, until an
alternative's evaluation clears it or the last fallback ends the run with the reason.
"""

from __future__ import annotations

from collections.abc import Sequence

import py_trees
from py_trees.behaviour import Behaviour
from py_trees.common import Access
from py_trees.composites import Selector
from py_trees.composites import Sequence as SequenceNode
from py_trees.decorators import Inverter, Retry

from rex_bt.behaviours.conditions import Failed, PathEnabled
from rex_bt.behaviours.evaluate import Evaluate
from rex_bt.behaviours.fallback import DeclareUnreachable, RetryWithAlternative
from rex_bt.behaviours.oneshot import Preplan, Start, StopActivity
from rex_bt.behaviours.operate import Operate
from rex_bt.behaviours.plan import Plan
from rex_bt.behaviours.repark import MoveTruck
from rex_bt.knowledge.fallbacks import ALTERNATIVES, MAX_TRIES
from rex_bt.vocabulary import ActivityName

LABELS = {  # how each alternative reads in `rex tree`
    "primary_lean": "leaning",
    "primary_heading": "with another heading",
    "primary_to_secondary": "with the air knife",
    "secondary_heading": "with another heading",
    "secondary_lance": "with the plunged lance",
    "secondary_trench": "as a trench",
    "scan_closer": "from closer",
    "scan_pothole": "by potholing",
    "scan_pothole_wide": "by potholing wider",
}
# alternatives worked by another tool
TOOL_ACTIVITY: dict[str, ActivityName] = {"primary_to_secondary": "secondary",
                                          "scan_pothole": "secondary",
                                          "scan_pothole_wide": "secondary"}


def create_alternative(activity: ActivityName, kind: str) -> Behaviour:
    """One alternative: rewrite the failed decision, work it, evaluate it (retried if it may).

    Args:
        activity: the activity the alternative serves.
        kind: the fallback's name (`knowledge/fallbacks.py`).

    Returns:
        The alternative's subtree.
    """
    label = LABELS[kind]
    branch = SequenceNode(
        f"{activity.capitalize()} {label}", memory=True,
        children=[RetryWithAlternative(activity, kind, label),
                  Operate(TOOL_ACTIVITY.get(kind, activity)), Evaluate(activity)],
    )
    tries = MAX_TRIES.get(kind, 1)
    if tries == 1:
        return branch
    return Retry(f"{activity.capitalize()} {label}, up to {tries} times", branch, tries)


def create_repark(activity: ActivityName) -> Behaviour:
    """Re-park the truck where the failed plan works, work it, evaluate it (issue 24).

    Args:
        activity: the activity whose plan the move serves.

    Returns:
        The re-park subtree.
    """
    return SequenceNode(
        f"{activity.capitalize()} from elsewhere", memory=True,
        children=[MoveTruck(activity), Operate(activity), Evaluate(activity)],
    )


def create_activity_tree(activity: ActivityName, movable: bool = False) -> Behaviour:
    """Plan, operate, evaluate one activity; if it cannot, the alternatives, then why not.

    Args:
        activity: scan, primary or secondary.
        movable: the truck may re-park (issue 24): the last alternative moves it.

    Returns:
        The activity's subtree.
    """
    work = SequenceNode(
        f"{activity.capitalize()} activity", memory=True,
        children=[PathEnabled(activity), Inverter(f"{activity.capitalize()} not failed?",
                                                  Failed(activity)),
                  Plan(activity), Operate(activity), Evaluate(activity)],
    )
    alternatives = Selector(
        f"{activity.capitalize()} alternatives", memory=True,
        children=[*(create_alternative(activity, kind) for kind in ALTERNATIVES[activity]),
                  *([create_repark(activity)] if movable else []),
                  DeclareUnreachable(activity)],
    )
    fallback = SequenceNode(
        f"{activity.capitalize()} fallbacks", memory=True,
        children=[PathEnabled(activity), Failed(activity), alternatives],
    )
    return Selector(activity.capitalize(), memory=False, children=[work, fallback])


def create_mission_tree(movable: bool = False) -> Behaviour:
    """The Monitor/Controller: the activities in the priority a reactive selector needs.

    Args:
        movable: the world's truck may re-park (each activity's last alternative moves it).

    Returns:
        The Monitor/Controller's reactive selector.
    """
    return Selector(
        "Monitor/Controller", memory=False,
        children=[
            SequenceNode("Stop", memory=True, children=[PathEnabled("stop"), StopActivity()]),
            create_activity_tree("secondary", movable),
            create_activity_tree("primary", movable),
            create_activity_tree("scan", movable),
            SequenceNode("Preplan", memory=True, children=[PathEnabled("preplan"), Preplan()]),
            SequenceNode("Start", memory=True, children=[PathEnabled("start"), Start()]),
        ],
    )


def blackboard_access(root: Behaviour) -> dict[str, tuple[tuple[str, ...], tuple[str, ...]]]:
    """Each blackboard key the leaves declare -> (the leaf kinds writing it, those only reading).

    Read from the leaves' `BLACKBOARD` declarations, so it needs no run; in a run every leaf
    registers exactly these keys, with this access, in the run's namespace.

    Args:
        root: the tree's root.

    Returns:
        Key -> (writers, readers), each sorted.
    """
    writers: dict[str, list[str]] = {}
    readers: dict[str, list[str]] = {}
    for node in root.iterate():
        for key, access in getattr(type(node), "BLACKBOARD", {}).items():
            table = writers if access == Access.WRITE else readers
            kinds = table.setdefault(key, [])
            if type(node).__name__ not in kinds:
                kinds.append(type(node).__name__)
    return {key: (tuple(writers.get(key, ())),
                  tuple(k for k in readers.get(key, ()) if k not in writers.get(key, ())))
            for key in sorted({*writers, *readers})}


def create_rex_tree(guards: Sequence[Behaviour] = (), movable: bool = False) -> Behaviour:
    """The whole tree: the safety guards first, re-checked every tick, then the mission.

    Args:
        guards: the safety guards, in the order they are checked.
        movable: the world's truck may re-park (issue 24).

    Returns:
        The root of the run's tree.
    """
    guard_node = SequenceNode(
        "Safety guards", memory=False,
        children=list(guards) or [py_trees.behaviours.Success("No guards fitted")],
    )
    return SequenceNode("REX", memory=False,
                        children=[guard_node, create_mission_tree(movable)])
