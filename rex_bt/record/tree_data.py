"""The behaviour tree as plain data: its shape once, then compact status snapshots.

`tree_shape(root)` lists the nodes in pre-order (the order every snapshot uses) with their kind
in BehaviorTree.CPP's vocabulary; `tree_snapshot(root)` is one letter per node (R running,
S success, F failure, I idle/INVALID) and the feedback of the nodes that are not idle, so an idle
node never carries a stale message. `TreeText` draws the tree with its statuses as
`py_trees.display.unicode_tree` does, from a kept pre-order. Only py_trees is imported: the
runner emits these.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from operator import attrgetter

from py_trees.behaviour import Behaviour
from py_trees.common import Status
from py_trees.composites import Composite, Parallel, Selector, Sequence
from py_trees.decorators import Decorator
from py_trees.display import unicode_symbols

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
    """Status letters in pre-order, and feedback {index: message} of the nodes not idle."""
    return snapshot_of(preorder_nodes(root))


def preorder_nodes(root: Behaviour) -> tuple[Behaviour, ...]:
    """The nodes in pre-order, once: a run's tree keeps its shape, so each tick reuses them."""
    return tuple(node for node, _ in preorder(root))


def snapshot_of(nodes: tuple[Behaviour, ...]) -> tuple[str, dict[str, str]]:
    """`tree_snapshot` of the tree whose pre-order is `nodes` (`preorder_nodes`).

    Run after every tick, so it looks letters up by the status member's identity (an Enum's
    hash is Python code) over a kept node list, not a walk.
    """
    letter = _LETTER_BY_ID
    invalid = Status.INVALID
    feedback = {str(i): str(node.feedback_message) for i, node in enumerate(nodes)
                if node.status is not invalid and node.feedback_message}
    return "".join([letter[id(node.status)] for node in nodes]), feedback


status_of = attrgetter("status")
feedback_of = attrgetter("feedback_message")


def _kind_of(node: Behaviour) -> str:
    """The class's part of its py_trees display symbol (`_generate_text_tree`'s order of tests)."""
    if isinstance(node, Parallel):
        return "parallel"
    if isinstance(node, Decorator):
        return "decorator"
    if isinstance(node, Sequence):
        return "sequence"
    if isinstance(node, Selector):
        return "selector"
    return "behaviour"


class TreeText:
    """`py_trees.display.unicode_tree(root, show_status=True)`, drawn from a kept pre-order.

    py_trees walks the tree through nested generators, tests each node's class against four
    abstract classes and compares its UUID with the tip's; this keeps the nodes, their depths
    and their classes' kinds (a run's tree keeps its shape) and compares identities, so that
    drawing at every change of the running leaf stays cheap. Names, memory, statuses and
    feedback are read when drawn, as py_trees reads them.
    """

    def __init__(self, root: Behaviour) -> None:
        depth: dict[int, int] = {}
        nodes: list[Behaviour] = []
        indents: list[int] = []
        for node, parent in preorder(root):
            depth[id(node)] = 0 if parent is None else depth[id(parent)] + 1
            nodes.append(node)
            indents.append(depth[id(node)])
        self.root = root
        self.nodes = tuple(nodes)
        self.indents = tuple(indents)
        self.kinds = tuple(_kind_of(node) for node in nodes)

    def draw(self) -> str:
        """The tree's text now: one line per node, the running tip in bold."""
        symbols = unicode_symbols
        bold, reset, space = symbols["bold"], symbols["bold_reset"], symbols["space"]
        status_symbol = {id(status): symbols[status] for status in Status}  # no Enum hashing
        tip = self.root.tip()
        lines: list[str] = []
        for node, indent, kind in zip(self.nodes, self.indents, self.kinds, strict=True):
            if kind == "sequence" or kind == "selector":
                memory = getattr(node, "memory", False)
                kind = f"{kind}_with_memory" if memory else f"{kind}_without_memory"
            mark = symbols[kind]
            name = node.name.replace("\n", " ")
            message = "" if not node.feedback_message else " -- " + node.feedback_message
            status = status_symbol[id(node.status)]
            if node is tip:
                lines.append(f"{space * 4 * indent}{bold}{mark}{reset} {bold}{name} [{reset}"
                             f"{bold}{status}{reset}{bold}]{message}{reset}\n")
            else:
                lines.append(f"{space * 4 * indent}{mark} {name} [{status}]{message}\n")
        return "".join(lines)
