"""The runner's tree watch: events as before, with no snapshot while nothing in the tree changed."""

from __future__ import annotations

from types import SimpleNamespace
from typing import Any

import py_trees
import pytest
from py_trees.common import Status

import rex_bt.run.runner as runner
from rex_bt.record.events import EventBus


def _ctx() -> Any:
    return SimpleNamespace(tally=SimpleNamespace(clips=1, extensions=0),
                           link=SimpleNamespace(passed=2))


def test_no_snapshot_while_no_status_or_message_changed(monkeypatch: pytest.MonkeyPatch) -> None:
    """Ticks that change no node's status or feedback take no snapshot and publish no status."""
    calls: list[int] = []
    real = runner.snapshot_of

    def counted(nodes: Any) -> Any:
        calls.append(1)
        return real(nodes)

    monkeypatch.setattr(runner, "snapshot_of", counted)
    leaf = py_trees.behaviours.Running("work")
    root = py_trees.composites.Sequence("root", memory=False, children=[leaf])
    bus = EventBus()
    watch = runner._TreeWatch(root, bus, None)
    for _ in range(5):
        root.tick_once()
        watch.after_tick(_ctx())
    assert len(calls) == 1
    leaf.feedback_message = "halfway"  # a new message is a change
    watch.after_tick(_ctx())
    root.stop(Status.INVALID)  # and so is a new status
    watch.after_tick(_ctx())
    assert len(calls) == 3
    kinds = [e.kind for e in bus.events]
    assert kinds.count("tick") == 7 and kinds.count("tree_status") == 3
