"""One tick of the tree by plain calls: py_trees' tick without its generators (issue 27).

py_trees ticks a tree as nested generators: every node's `tick()` yields itself and re-yields
each descendant's yields, so a leaf at depth d is passed up d frames, and every composite and
decorator formats a debug message on each tick and stop before asking whether debug is on. With
no visitors (the runner's case) nothing reads those yields. `tick(node)` does what
`for _ in node.tick(): pass` does for the stock `Sequence`, `Selector` and decorators that keep
py_trees' `tick` and `stop`, and for `QuietLeaf`s, in the same order of `initialise`, `update`,
`terminate` and status changes; any other node is ticked by its own generator. With py_trees'
logging below INFO the caller uses py_trees' own tick (`debugging()`), messages included.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from py_trees.behaviour import Behaviour
from py_trees.common import Status
from py_trees.composites import Selector, Sequence
from py_trees.decorators import Decorator

from rex_bt.quiet_leaf import QuietLeaf, debugging

__all__ = ["debugging", "stop", "tick"]

RUNNING, SUCCESS, FAILURE, INVALID = (Status.RUNNING, Status.SUCCESS, Status.FAILURE,
                                      Status.INVALID)
_STATUSES = tuple(Status)
_Walk = Callable[[Any], None]  # takes the node class it was chosen for
_Stop = Callable[[Any, Status], None]


def tick(node: Behaviour) -> None:
    """Tick `node` and its subtree once, as `for _ in node.tick(): pass` would.

    Args:
        node: the root of the subtree (debug logging off: the caller checks `debugging()`).
    """
    kind = type(node)
    walk = _TICKS.get(kind)
    if walk is None:
        walk = _TICKS[kind] = _tick_of(kind)
    walk(node)


def stop(node: Behaviour, new_status: Status) -> None:
    """`node.stop(new_status)`, as plain calls for the nodes `tick` knows.

    Args:
        node: the node to stop, with its running descendants.
        new_status: the status it stops with (INVALID: a halt from above).
    """
    kind = type(node)
    walk = _STOPS.get(kind)
    if walk is None:
        walk = _STOPS[kind] = _stop_of(kind)
    walk(node, new_status)


def _tick_sequence(node: Sequence) -> None:
    """py_trees 2.6 `Sequence.tick`."""
    children = node.children
    index = 0
    if node.status is not RUNNING:
        node.current_child = children[0] if children else None
        for child in children:
            if child.status is not INVALID:
                stop(child, INVALID)
        node.initialise()
    elif node.memory and node.current_child is not None:
        index = children.index(node.current_child)
    else:
        node.current_child = children[0] if children else None
    if not children:
        node.current_child = None
        stop(node, SUCCESS)
        return
    for child in children[index:]:
        tick(child)
        if child.status is not SUCCESS:
            if not node.memory:  # invalidate the rest of the sequence: no dangling runners
                for later in children[index + 1:]:
                    if later.status is not INVALID:
                        stop(later, INVALID)
            if child.status is not RUNNING:
                stop(node, child.status)
            else:
                node.status = child.status
            return
        if index + 1 < len(children):
            node.current_child = children[index + 1]
            index += 1
    stop(node, SUCCESS)


def _tick_selector(node: Selector) -> None:
    """py_trees 2.6 `Selector.tick`."""
    children = node.children
    if node.status is not RUNNING:
        node.current_child = children[0] if children else None
        node.initialise()
    if not children:
        node.current_child = None
        stop(node, FAILURE)
        return
    index = 0
    if node.memory:
        assert node.current_child is not None
        index = children.index(node.current_child)
        for child in children[:index]:
            if child.status is not INVALID:
                stop(child, INVALID)
    previous = node.current_child
    for child in children[index:]:
        tick(child)
        if child.status is RUNNING or child.status is SUCCESS:
            node.current_child = child
            if previous is None or previous is not child:  # interrupted: stop the lower ones
                passed = False
                for other in children:
                    if passed and other.status is not INVALID:
                        stop(other, INVALID)
                    passed = passed or other is child
            if child.status is SUCCESS:
                stop(node, child.status)
            else:
                node.status = child.status
            return
    stop(node, FAILURE)
    node.current_child = children[-1]


def _tick_decorator(node: Decorator) -> None:
    """py_trees 2.6 `Decorator.tick`."""
    if node.status is not RUNNING:
        node.initialise()
    tick(node.decorated)
    new_status = node.update()
    if new_status not in _STATUSES:
        node.logger.error(f"A behaviour returned an invalid status, setting to INVALID "
                          f"[{new_status}][{node.name}]")
        new_status = INVALID
    if new_status is not RUNNING:
        stop(node, new_status)
    node.status = new_status


def _tick_leaf(node: QuietLeaf) -> None:
    node.tick_quietly()


def _tick_generator(node: Behaviour) -> None:
    for _ in node.tick():
        pass


def _stop_composite(node: Sequence | Selector, new_status: Status) -> None:
    """py_trees 2.6 `Composite.stop` (what `Sequence.stop` and `Selector.stop` call)."""
    if new_status is INVALID:
        node.current_child = None
        for child in node.children:
            if child.status is not INVALID:
                stop(child, new_status)
    node.terminate(new_status)
    node.status = new_status
    node.iterator = node.tick()


def _stop_decorator(node: Decorator, new_status: Status) -> None:
    """py_trees 2.6 `Decorator.stop`."""
    node.terminate(new_status)
    if new_status is INVALID:
        stop(node.decorated, new_status)
    if node.decorated.status is RUNNING:
        stop(node.decorated, INVALID)
    node.status = new_status


def _stop_leaf(node: QuietLeaf, new_status: Status) -> None:
    node.stop_quietly(new_status)


def _stop_own(node: Behaviour, new_status: Status) -> None:
    node.stop(new_status)


def _tick_of(kind: type[Behaviour]) -> _Walk:
    """How to tick a node of class `kind`: plain calls where its tick is py_trees' stock one."""
    if kind is Sequence:
        return _tick_sequence
    if kind is Selector:
        return _tick_selector
    if issubclass(kind, Decorator) and kind.tick is Decorator.tick and (
            kind.stop is Decorator.stop):
        return _tick_decorator
    if issubclass(kind, QuietLeaf) and kind.tick is QuietLeaf.tick and (
            kind.stop is QuietLeaf.stop):
        return _tick_leaf
    return _tick_generator


def _stop_of(kind: type[Behaviour]) -> _Stop:
    """How to stop a node of class `kind`: plain calls where its stop is py_trees' stock one."""
    if kind is Sequence or kind is Selector:
        return _stop_composite
    if issubclass(kind, Decorator) and kind.stop is Decorator.stop:
        return _stop_decorator
    if issubclass(kind, QuietLeaf) and kind.stop is QuietLeaf.stop:
        return _stop_leaf
    return _stop_own


_TICKS: dict[type[Behaviour], _Walk] = {}
_STOPS: dict[type[Behaviour], _Stop] = {}
