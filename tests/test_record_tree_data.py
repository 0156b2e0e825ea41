"""`TreeText` draws the tree exactly as py_trees' `unicode_tree(root, show_status=True)` does."""

from __future__ import annotations

import random

import py_trees
import pytest
from py_trees.common import Status

from rex_bt.record.tree_data import TreeText
from rex_bt.run.trees import create_rex_tree
from rex_bt.safety.guards import create_guards


@pytest.fixture(params=[("", ""), ("<b>", "</b>")], ids=["plain", "bold"])
def symbols(request: pytest.FixtureRequest, monkeypatch: pytest.MonkeyPatch) -> None:
    """py_trees' symbols without escapes (not a terminal) and with a marked bold."""
    bold, reset = request.param
    monkeypatch.setitem(py_trees.display.unicode_symbols, "bold", bold)
    monkeypatch.setitem(py_trees.display.unicode_symbols, "bold_reset", reset)


@pytest.mark.usefixtures("symbols")
@pytest.mark.parametrize("seed", range(6))
def test_text_equals_py_trees_unicode_tree(seed: int) -> None:
    """The REX tree with random statuses, messages and a running tip: the same text, bytewise."""
    root = create_rex_tree(create_guards(), movable=bool(seed % 2))
    root.add_child(py_trees.composites.Parallel(
        "a parallel\nnamed on two lines", py_trees.common.ParallelPolicy.SuccessOnAll(),
        children=[py_trees.behaviours.Running("runs")]))
    text = TreeText(root)
    rng = random.Random(seed)
    nodes = list(root.iterate())
    for _ in range(5):
        for node in nodes:
            node.status = rng.choice(list(Status))
            node.feedback_message = rng.choice(["", "ok", "3 sent, 2 to go"])
        path = root  # a running path from the root, so the tip is deep
        while path.children:
            path.status = Status.RUNNING
            child = rng.choice(path.children)
            if hasattr(path, "current_child"):
                path.current_child = child
            path = child
        path.status = Status.RUNNING
        assert text.draw() == py_trees.display.unicode_tree(root, show_status=True)
