"""The behaviour tree as plain data: its shape once, then compact status snapshots.

`tree_shape(root)` lists the nodes in pre-order (the order every snapshot uses) with their kind
in BehaviorTree.CPP's vocabulary; `tree_snapshot(root)` is one letter per node (R running,
S success, F failure, I idle/INVALID) and the feedback of the nodes that are not idle, so an idle
node never carries a stale message. Only py_trees is imported: the runner emits these.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

from py_trees.behaviour import Behaviour
from py_trees.common import Status
from py_trees.composites import Composite, Selector, Sequence
from py_trees.decorators import Decorator

STATUS_LETTER = {Status.RUNNING: "R", Status.SUCCESS: "S", Status.FAILURE: "F",
                 Status.INVALID: "I"}
_LETTER_BY_ID = {id(status): letter for status, letter in STATUS_LETTER.items()}
# modules whose leaves only check something (BehaviorTree.CPP "Condition"); the rest act
_CONDITION_MODULES = ("rex_bt.behaviours.conditions", "rex_bt.safety.guards")


@dataclass(frozen=True)
class TreeNode:
    """One node: pre-order index, parent index (-1 at the root), name, class, BTCPP kind."""

    index: int
    parent: int
    name: str
    cls: str
    kind: str  # ReactiveSequence | Sequence | ReactiveFallback | Fallback | Decorator | ...

    def as_json(self) -> dict[str, object]:
        """The node as a JSON-able dict (keys i, p, name, cls, kind)."""
        return {"i": self.index, "p": self.parent, "name": self.name, "cls": self.cls,
                "kind": self.kind}


def preorder(root: Behaviour) -> Iterator[tuple[Behaviour, Behaviour | None]]:
    """Every node with its parent, parents before children, children in order."""
    stack: list[tuple[Behaviour, Behaviour | None]] = [(root, None)]
    while stack:
        node, parent = stack.pop()
        yield node, parent
        stack.extend((child, node) for child in reversed(node.children))


def kind_of(node: Behaviour) -> str:
    """BehaviorTree.CPP's name for the node's control flow, or Action / Condition for a leaf."""
    memory = bool(getattr(node, "memory", False))
    if isinstance(node, Sequence):
        return "Sequence" if memory else "ReactiveSequence"
    if isinstance(node, Selector):
        return "Fallback" if memory else "ReactiveFallback"
    if isinstance(node, Decorator):
        return "Decorator"
    if isinstance(node, Composite):
        return "Parallel"
    return "Condition" if type(node).__module__ in _CONDITION_MODULES else "Action"


def tree_shape(root: Behaviour) -> list[TreeNode]:
    """The nodes of the tree in pre-order."""
    index: dict[int, int] = {}
    out: list[TreeNode] = []
    for node, parent in preorder(root):
        index[id(node)] = len(out)
        out.append(TreeNode(len(out), -1 if parent is None else index[id(parent)], node.name,
                            type(node).__name__, kind_of(node)))
    return out


def tree_snapshot(root: Behaviour) -> tuple[str, dict[str, str]]:
    """Status letters in pre-order, and feedback {index: message} of the nodes not idle.

    Run after every tick, so it walks the tree without `preorder`'s generator and tuples and
    looks letters up by the status member's identity (an Enum's hash is Python code); the
    order and the result are preorder's.
    """
    letters: list[str] = []
    feedback: dict[str, str] = {}
    invalid = Status.INVALID
    stack = [root]
    while stack:
        node = stack.pop()
        status = node.status
        if status is not invalid and node.feedback_message:
            feedback[str(len(letters))] = str(node.feedback_message)
        letters.append(_LETTER_BY_ID[id(status)])
        if node.children:
            stack.extend(reversed(node.children))
    return "".join(letters), feedback
