"""The BehaviorTree.CPP export builds and ticks in BT.CPP 4.8 (behaviortreepy) as py_trees does.

Both engines tick the real tree's structure with scripted leaves over one small world (the enabled
path, the failed activities): conditions read it, actions take their next scripted result and
change it as their real counterparts do. Each scenario fails its way down one fallback; the
leaves ticked, tick by tick, must be the same in both engines.

behaviortreepy registers Python leaves with no ports (its `providedPorts()` is empty), and BT.CPP
refuses a port attribute that its node type does not declare. So the test makes BT.CPP's port
check itself against the export's TreeNodesModel, then hands the binding the tree without the
declared ports (the leaves read their activity from the model-checked export instead).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import pytest
from py_trees.behaviour import Behaviour
from py_trees.common import Status
from py_trees.composites import Selector, Sequence
from py_trees.decorators import Inverter, Retry

from rex_bt.commands.tree import ticked_tree
from rex_bt.knowledge.fallbacks import ALTERNATIVES, MAX_TRIES
from rex_bt.record.tree_data import kind_of, preorder
from rex_bt.run.trees import LABELS
from rex_bt.viz.tree_export import PORT_TYPE, btcpp_xml

NEXT = {"scan": "primary", "primary": "secondary", "secondary": "stop"}
MAX_TICKS = 400
_CONTROL = {"Sequence", "ReactiveSequence", "Fallback", "ReactiveFallback", "Inverter",
            "RetryUntilSuccessful"}


@dataclass
class World:
    """What the scripted leaves read and change, and the leaves ticked, one list per tick."""

    script: dict[str, list[str]]  # leaf name -> results still to give, S/F/R (then: S)
    path: str = "start"
    failed: set[str] = field(default_factory=set)
    ticks: list[list[str]] = field(default_factory=list)

    def leaf(self, cls: str, name: str, activity: str | None) -> str:
        """Tick one leaf: record it, then answer (S, F or R) as its real counterpart would."""
        self.ticks[-1].append(name)
        if cls == "PathEnabled":
            return "S" if self.path == activity else "F"
        if cls == "Failed":
            return "S" if activity in self.failed else "F"
        if activity is None and cls not in ("Start", "Preplan", "StopActivity"):
            return "S"  # a safety guard: all clear
        queued = self.script.get(name, [])
        result = queued.pop(0) if queued else "S"
        if result == "F" and cls in ("Plan", "Operate", "Evaluate"):
            self.failed.add(str(activity))  # the real leaf records why on the blackboard
        elif result == "S":
            self._succeeded(cls, activity)
        return result

    def _succeeded(self, cls: str, activity: str | None) -> None:
        if cls == "Start":
            self.path = "preplan"
        elif cls == "Preplan":
            self.path = "scan"
        elif cls == "Evaluate":
            self.failed.discard(str(activity))
            self.path = NEXT[str(activity)]
        elif cls == "DeclareUnreachable":
            self.path = "stop"
        elif cls == "StopActivity":
            self.path = "done"


def _leaf_ports(xml: str) -> dict[str, tuple[str, str | None]]:
    """Leaf name -> (node type, activity port), from the export; one meaning per name."""
    out: dict[str, tuple[str, str | None]] = {}
    tree = ET.fromstring(xml).find("BehaviorTree")
    assert tree is not None
    for element in tree.iter():
        if element.tag in _CONTROL or element.tag == "BehaviorTree":
            continue
        entry = (element.tag, element.get("activity"))
        assert out.setdefault(element.get("name", ""), entry) == entry
    return out


def _model_ports(doc: ET.Element) -> dict[str, dict[str, str]]:
    """Node type -> {port name: type} as the TreeNodesModel declares them."""
    model = doc.find("TreeNodesModel")
    assert model is not None
    return {e.get("ID", ""): {p.get("name", ""): p.get("type", "") for p in e.findall("input_port")}
            for e in model}


def _check_ports_and_strip(xml: str) -> str:
    """BT.CPP's port check against the model, then the tree without the ports it declares.

    Every attribute but `name` must be a port the model declares, typed; the binding cannot
    declare ports, so it gets the tree without them.
    """
    doc = ET.fromstring(xml)
    ports = _model_ports(doc)
    tree = doc.find("BehaviorTree")
    assert tree is not None
    for element in tree.iter():
        if element.tag in _CONTROL or element.tag == "BehaviorTree":
            continue
        given = set(element.attrib) - {"name"}
        declared = ports[element.tag]
        assert given <= set(declared), (element.tag, given)
        assert all(declared[p] == PORT_TYPE for p in given)
        for port in given:
            del element.attrib[port]
    return ET.tostring(doc, encoding="unicode")


def _py_trees_mirror(node: Behaviour, world: World) -> Behaviour:
    """The real tree's structure with each leaf replaced by a scripted one."""
    if isinstance(node, Retry):
        return Retry(node.name, _py_trees_mirror(node.decorated, world), node.num_failures)
    if isinstance(node, Inverter):
        return Inverter(node.name, _py_trees_mirror(node.decorated, world))
    children = [_py_trees_mirror(c, world) for c in node.children]
    if isinstance(node, Sequence):
        return Sequence(node.name, memory=node.memory, children=children)
    if isinstance(node, Selector):
        return Selector(node.name, memory=node.memory, children=children)
    assert not node.children, type(node)
    activity = getattr(node, "activity", None)
    return _Scripted(node.name, type(node).__name__, activity, world)


class _Scripted(Behaviour):
    def __init__(self, name: str, cls: str, activity: str | None, world: World) -> None:
        super().__init__(name)
        self.cls, self.activity, self.world = cls, activity, world

    def update(self) -> Status:
        return _PY_TREES[self.world.leaf(self.cls, self.name, self.activity)]


_PY_TREES = {"S": Status.SUCCESS, "F": Status.FAILURE, "R": Status.RUNNING}


def _run(world: World, tick: Callable[[], Any]) -> list[list[str]]:
    while world.path != "done" and len(world.ticks) < MAX_TICKS:
        world.ticks.append([])
        tick()
    assert world.path == "done", f"no end after {MAX_TICKS} ticks"
    return world.ticks


def _py_trees_ticks(script: dict[str, list[str]]) -> list[list[str]]:
    world = World({k: list(v) for k, v in script.items()})
    root = _py_trees_mirror(ticked_tree(), world)
    return _run(world, root.tick_once)


def _btcpp_ticks(bt: Any, xml: str, script: dict[str, list[str]]) -> list[list[str]]:
    world = World({k: list(v) for k, v in script.items()})
    leaves = _leaf_ports(xml)
    errors: list[BaseException] = []
    factory = bt.BehaviorTreeFactory()

    status = {"S": bt.NodeStatus.SUCCESS, "F": bt.NodeStatus.FAILURE,
              "R": bt.NodeStatus.RUNNING}

    def tick_fn(node: Any) -> Any:
        try:
            cls, activity = leaves[node.name()]
            return status[world.leaf(cls, node.name(), activity)]
        except BaseException as err:  # the binding would turn it into FAILURE: keep it
            errors.append(err)
            raise

    for element in ET.fromstring(xml).find("TreeNodesModel") or []:
        if element.tag == "Condition":
            factory.register_simple_condition(element.get("ID"), tick_fn)
        else:  # stateful: an action may run for several ticks, as Operate does
            factory.register_simple_stateful_action(element.get("ID"), tick_fn, tick_fn)
    tree = factory.create_tree_from_text(_check_ports_and_strip(xml))
    ticks = _run(world, tree.tick_exactly_once)  # once: never re-ticked on a wake-up signal
    assert not errors, errors
    return ticks


def _down_each_fallback() -> dict[str, dict[str, list[str]]]:
    """Scenarios: each activity's plan fails; its first k alternatives fail, the next works.

    Every activity's first Operate runs for two ticks (as the real one runs while the arm
    moves), so the reactive parents re-check above a running leaf too.
    """
    running = {f"Operate {a}": ["R", "R", "S"] for a in ALTERNATIVES}
    out: dict[str, dict[str, list[str]]] = {"no failure": dict(running)}
    for activity, kinds in ALTERNATIVES.items():
        for k in range(len(kinds) + 1):
            script = {**running, f"Plan {activity}": ["F"]}
            for kind in kinds[:k]:
                script[f"Retry {activity} {LABELS[kind]}"] = ["F"] * MAX_TRIES.get(kind, 1)
            ends = "unreachable" if k == len(kinds) else LABELS[kinds[k]]
            out[f"{activity}: {k} alternatives fail, then {ends}"] = script
            if k < len(kinds) and MAX_TRIES.get(kinds[k], 1) > 1:  # a retry that works later
                again = {**script, f"Retry {activity} {LABELS[kinds[k]]}": ["F"]}
                out[f"{activity}: {k} alternatives fail, {ends} works on its second try"] = again
    return out


SCENARIOS = _down_each_fallback()


@pytest.fixture(scope="module")
def bt() -> Any:
    """behaviortreepy, or a skip naming why it cannot be imported."""
    try:
        import behaviortreepy
    except ImportError as err:
        pytest.skip(f"behaviortreepy cannot be imported ({err}); pip install behaviortreepy")
    return behaviortreepy


@pytest.mark.parametrize("name", list(SCENARIOS))
def test_btcpp_ticks_the_leaves_py_trees_ticks(bt: Any, name: str) -> None:
    """BT.CPP 4.8 builds the export and, scripted alike, ticks the same leaves tick by tick."""
    xml = btcpp_xml(ticked_tree())
    ours = _py_trees_ticks(SCENARIOS[name])
    theirs = _btcpp_ticks(bt, xml, SCENARIOS[name])
    assert len(theirs) == len(ours)
    for n, (a, b) in enumerate(zip(ours, theirs, strict=True)):
        assert a == b, f"tick {n}: py_trees {a} != BT.CPP {b}"


def test_scenarios_go_down_every_alternative() -> None:
    """Between them the scenarios tick every alternative of every activity and its give-up."""
    ticked = {leaf for script in SCENARIOS.values() for tick in _py_trees_ticks(script)
              for leaf in tick}
    for activity, kinds in ALTERNATIVES.items():
        for kind in kinds:
            assert f"Retry {activity} {LABELS[kind]}" in ticked
        assert f"{activity.capitalize()} unreachable" in ticked


def test_every_activity_leaf_has_its_activity_port_and_every_retry_its_attempts() -> None:
    """Plan, Operate, Evaluate and PathEnabled carry `activity`; each retry its num_attempts."""
    root = ticked_tree()
    doc = ET.fromstring(btcpp_xml(root))
    tree = doc.find("BehaviorTree")
    assert tree is not None
    elements = list(tree.iter())[1:]
    seen: set[str] = set()
    for element, (node, _) in zip(elements, preorder(root), strict=True):
        if isinstance(node, Retry):
            assert element.get("num_attempts") == str(node.num_failures)
        if type(node).__name__ in ("Plan", "Operate", "Evaluate", "PathEnabled"):
            assert element.get("activity") == node.activity
            seen.add(type(node).__name__)
    assert seen == {"Plan", "Operate", "Evaluate", "PathEnabled"}
    ports = _model_ports(doc)
    for cls in seen:
        assert ports[cls] == {"activity": PORT_TYPE}
    assert kind_of(root) == "ReactiveSequence"
