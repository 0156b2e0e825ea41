"""The tree ticked by plain calls does what py_trees' generator tick does, call for call."""

from __future__ import annotations

import random

import py_trees
import pytest
from py_trees.behaviour import Behaviour
from py_trees.common import Status
from py_trees.composites import Selector, Sequence
from py_trees.decorators import Inverter, Retry

from rex_bt.quiet_leaf import QuietLeaf
from rex_bt.run import tree_tick

STATUSES = (Status.RUNNING, Status.SUCCESS, Status.FAILURE)


class _Scripted(QuietLeaf):
    """A leaf returning seeded random statuses, writing its calls into a shared log."""

    def __init__(self, name: str, rng: random.Random, log: list[str]) -> None:
        super().__init__(name)
        self.rng, self.log = rng, log

    def initialise(self) -> None:
        self.log.append(f"{self.name} initialise")

    def update(self) -> Status:
        status = self.rng.choice(STATUSES)
        self.feedback_message = f"{status.name} at {len(self.log)}"
        self.log.append(f"{self.name} update {status.name}")
        return status

    def terminate(self, new_status: Status) -> None:
        self.log.append(f"{self.name} terminate {new_status.name}")


def _tree(seed: int, log: list[str]) -> Behaviour:
    """A REX-like tree: reactive and memory sequences and selectors, decorators, stock leaves."""
    rng = random.Random(seed)

    def leaf(name: str) -> Behaviour:
        return _Scripted(name, rng, log)

    def branch(name: str, depth: int) -> Behaviour:
        if depth == 0:
            return leaf(name)
        kids: list[Behaviour] = [branch(f"{name}.{i}", depth - 1) for i in range(3)]
        kids[1] = Inverter(f"{name} not", kids[1])
        memory = seed % 2 == depth % 2
        if depth % 2:  # a selector of three may fail as a whole
            return Selector(name, memory=memory, children=kids)
        kids.append(Retry(f"{name} retry", branch(f"{name}.r", depth - 1), 2))
        return Sequence(name, memory=memory, children=kids)

    return Sequence("root", memory=False, children=[
        Sequence("guards", memory=False, children=[
            leaf("g1"), py_trees.behaviours.Success("stock")]),
        branch("m", 3)])


def _run(seed: int, plain: bool) -> list[str]:
    """Tick the seeded tree 60 times (a halt every 13th), logging calls, statuses and tips."""
    log: list[str] = []
    root = _tree(seed, log)
    nodes = list(root.iterate())
    for n in range(60):
        if n % 13 == 12:
            root.stop(Status.INVALID)
        elif plain:
            tree_tick.tick(root)
        else:
            for _ in root.tick():
                pass
        log.append(" ".join(f"{node.name}={node.status.name}:{node.feedback_message}"
                            f">{getattr(node.tip(), 'name', None)}" for node in nodes))
    return log


@pytest.mark.parametrize("seed", range(12))
def test_plain_tick_equals_generator_tick(seed: int) -> None:
    """On random scripts, every initialise, update, terminate, status, message and tip agree."""
    assert _run(seed, plain=True) == _run(seed, plain=False)


def test_plain_stop_equals_the_nodes_own_stop() -> None:
    """`tree_tick.stop` halts a running tree with py_trees' terminate calls and statuses."""
    logs: list[list[str]] = []
    for plain in (True, False):
        log: list[str] = []
        root = _tree(5, log)
        for _ in range(4):
            tree_tick.tick(root)
        log.append("halt")
        if plain:
            tree_tick.stop(root, Status.INVALID)
        else:
            root.stop(Status.INVALID)
        log.extend(f"{node.name}={node.status.name}" for node in root.iterate())
        logs.append(log)
    assert logs[0] == logs[1]


def test_a_node_with_its_own_tick_is_ticked_by_it() -> None:
    """A class that overrides `tick` keeps its own: the plain walk does not bypass it."""

    class Own(QuietLeaf):
        def tick(self):  # type: ignore[no-untyped-def]
            self.feedback_message = "own tick"
            yield from super().tick()

        def update(self) -> Status:
            return Status.SUCCESS

    leaf = Own("own")
    tree_tick.tick(Sequence("s", memory=False, children=[leaf]))
    assert leaf.feedback_message == "own tick" and leaf.status == Status.SUCCESS
