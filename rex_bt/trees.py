"""The paper's state-transition diagram (its Figure 2-2) as a py_trees tree.

    REX (sequence, reactive)
    ├── Safety guards (sequence, reactive): re-checked every tick; a failure halts the mission
    └── Monitor/Controller (selector, reactive): the branch whose path the last evaluation enabled
        ├── Stop
        ├── Secondary / Primary / Scan: [enabled? -> plan -> operate -> evaluate], else the
        │   fallback [enabled? -> failed? -> unreachable]
        ├── Preplan
        └── Start

Evaluate leaves enable the next path, as the paper's evaluation states do.
"""

from __future__ import annotations

from collections.abc import Sequence

import py_trees
from py_trees.behaviour import Behaviour
from py_trees.composites import Selector
from py_trees.composites import Sequence as SequenceNode

from rex_bt.behaviours.activities import DeclareUnreachable, Preplan, Start, StopActivity
from rex_bt.behaviours.conditions import Failed, PathEnabled
from rex_bt.behaviours.evaluate import Evaluate
from rex_bt.behaviours.operate import Operate
from rex_bt.behaviours.plan import Plan


def create_activity_tree(activity: str) -> Behaviour:
    """Plan, operate, evaluate one activity; if it cannot be done, end unreachable with why."""
    work = SequenceNode(
        f"{activity.capitalize()} activity", memory=True,
        children=[PathEnabled(activity), Plan(activity), Operate(activity), Evaluate(activity)],
    )
    fallback = SequenceNode(
        f"{activity.capitalize()} fallback", memory=True,
        children=[PathEnabled(activity), Failed(activity), DeclareUnreachable(activity)],
    )
    return Selector(activity.capitalize(), memory=False, children=[work, fallback])


def create_mission_tree() -> Behaviour:
    """The Monitor/Controller: the activities in the priority a reactive selector needs."""
    return Selector(
        "Monitor/Controller", memory=False,
        children=[
            SequenceNode("Stop", memory=True, children=[PathEnabled("stop"), StopActivity()]),
            create_activity_tree("secondary"),
            create_activity_tree("primary"),
            create_activity_tree("scan"),
            SequenceNode("Preplan", memory=True, children=[PathEnabled("preplan"), Preplan()]),
            SequenceNode("Start", memory=True, children=[PathEnabled("start"), Start()]),
        ],
    )


def create_rex_tree(guards: Sequence[Behaviour] = ()) -> Behaviour:
    """The whole tree: the safety guards first, re-checked every tick, then the mission."""
    guard_node = SequenceNode(
        "Safety guards", memory=False,
        children=list(guards) or [py_trees.behaviours.Success("No guards fitted")],
    )
    return SequenceNode("REX", memory=False, children=[guard_node, create_mission_tree()])
