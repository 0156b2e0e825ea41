"""QuietLeaf: py_trees' leaf tick and stop, less the debug strings when debug logging is off."""

from __future__ import annotations

from collections.abc import Iterator

import py_trees
import pytest
from py_trees.common import Status

from rex_bt.behaviours.base import RexBehaviour
from rex_bt.quiet_leaf import QuietLeaf
from rex_bt.safety.guards import Guard


class _Log:
    """A logger that records what it is asked to print."""

    def __init__(self) -> None:
        self.lines: list[str] = []

    def debug(self, msg: str) -> None:
        self.lines.append(msg)

    def error(self, msg: str) -> None:
        self.lines.append("error " + msg)


def _scripted(base: type[py_trees.behaviour.Behaviour], statuses: list[Status]
              ) -> py_trees.behaviour.Behaviour:
    """A leaf of class `base` whose update returns `statuses` in turn and records its calls."""

    class Leaf(base):  # type: ignore[misc, valid-type]
        def __init__(self) -> None:
            super().__init__("leaf")
            self.calls: list[str] = []
            self.script = iter(statuses)

        def initialise(self) -> None:
            self.calls.append("initialise")

        def update(self) -> Status:
            return next(self.script)

        def terminate(self, new_status: Status) -> None:
            self.calls.append(f"terminate {new_status.name}")

    return Leaf()


def _drive(leaf: py_trees.behaviour.Behaviour, ticks: int) -> Iterator[str]:
    for _ in range(ticks):
        leaf.tick_once()
        yield leaf.status.name
    leaf.stop(Status.INVALID)
    yield leaf.status.name


SCRIPT = [Status.RUNNING, Status.SUCCESS, Status.FAILURE, Status.RUNNING]


@pytest.mark.parametrize("base", [RexBehaviour, Guard])
def test_no_debug_strings_at_info(base: type[py_trees.behaviour.Behaviour]) -> None:
    """At py_trees' default level a REX leaf's ticks and stops ask its logger for nothing."""
    leaf = _scripted(base, SCRIPT)
    leaf.logger = _Log()  # type: ignore[assignment]
    list(_drive(leaf, len(SCRIPT)))
    assert leaf.logger.lines == []  # type: ignore[attr-defined]


@pytest.mark.parametrize("level", [py_trees.logging.Level.INFO, py_trees.logging.Level.DEBUG])
def test_same_statuses_and_calls_as_py_trees(level: py_trees.logging.Level) -> None:
    """A REX leaf's statuses, initialise and terminate calls are py_trees' own, at any level."""
    saved = py_trees.logging.level
    py_trees.logging.level = level
    try:
        ours, theirs = (_scripted(RexBehaviour, SCRIPT),
                        _scripted(py_trees.behaviour.Behaviour, SCRIPT))
        assert list(_drive(ours, 4)) == list(_drive(theirs, 4))
        assert ours.calls == theirs.calls  # type: ignore[attr-defined]
    finally:
        py_trees.logging.level = saved


def test_debug_level_keeps_py_trees_messages() -> None:
    """With debug logging on, a REX leaf logs exactly the messages py_trees' own leaf logs."""
    saved = py_trees.logging.level
    py_trees.logging.level = py_trees.logging.Level.DEBUG
    try:
        ours, theirs = (_scripted(RexBehaviour, SCRIPT),
                        _scripted(py_trees.behaviour.Behaviour, SCRIPT))
        ours.logger, theirs.logger = _Log(), _Log()  # type: ignore[assignment]
        list(_drive(ours, 4))
        list(_drive(theirs, 4))
        assert ours.logger.lines == theirs.logger.lines != []  # type: ignore[attr-defined]
    finally:
        py_trees.logging.level = saved


def test_stops_make_no_tick_generator_until_one_is_read() -> None:
    """A stop renews the tick iterator lazily: none is made until read, then it ticks the leaf."""
    leaf = _scripted(RexBehaviour, [Status.SUCCESS])  # type: ignore[type-abstract]
    assert isinstance(leaf, QuietLeaf)
    made: list[int] = []
    tick = leaf.tick

    def counted() -> Iterator[py_trees.behaviour.Behaviour]:
        made.append(1)
        return tick()

    leaf.tick = counted  # type: ignore[method-assign]
    for _ in range(5):
        leaf.stop_quietly(Status.INVALID)
    assert made == []
    leaf.tick_once()
    assert made == [1] and leaf.status == Status.SUCCESS
    assert getattr(leaf, "calls") == ["terminate INVALID"] * 5 + ["initialise",  # noqa: B009
                                                                   "terminate SUCCESS"]
