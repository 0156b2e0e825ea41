"""The per-tick tree snapshot gives preorder's letters and feedback: its fast walk changes none."""

from __future__ import annotations

import py_trees
from py_trees.common import Status

from rex_bt.record.tree_data import STATUS_LETTER, preorder, tree_snapshot


def _reference(root: py_trees.behaviour.Behaviour) -> tuple[str, dict[str, str]]:
    letters, feedback = [], {}
    for i, (node, _) in enumerate(preorder(root)):
        letters.append(STATUS_LETTER[node.status])
        if node.status != Status.INVALID and node.feedback_message:
            feedback[str(i)] = str(node.feedback_message)
    return "".join(letters), feedback


def test_snapshot_matches_preorder_after_each_tick() -> None:
    """Over several ticks of a nested tree with running, failing and idle nodes, both agree."""
    a = py_trees.behaviours.StatusQueue("a", [Status.RUNNING, Status.SUCCESS], Status.SUCCESS)
    b = py_trees.behaviours.Failure("b")
    c = py_trees.behaviours.Running("c")
    inner = py_trees.composites.Selector("inner", memory=False, children=[b, c])
    root = py_trees.composites.Sequence("root", memory=True, children=[a, inner])
    b.feedback_message = "stale"  # an idle node's message is never reported
    assert tree_snapshot(root) == _reference(root)  # all idle: no feedback at all
    for _ in range(3):
        root.tick_once()
        c.feedback_message = "working"
        assert tree_snapshot(root) == _reference(root)
    assert "R" in tree_snapshot(root)[0]
