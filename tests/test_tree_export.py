"""`rex tree` prints and exports the tree the runner ticks: guards, dot, BehaviorTree.CPP XML."""

from __future__ import annotations

import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

from rex_bt.commands.tree import ticked_tree
from rex_bt.record.tree_data import kind_of, preorder, tree_shape
from rex_bt.viz.tree_export import BTCPP_DECORATORS, btcpp_xml, dot_text

ROOT = Path(__file__).resolve().parents[1]
_CONTROL = {"Sequence", "ReactiveSequence", "Fallback", "ReactiveFallback"}


def _rex(*argv: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "rex_bt.cli", *argv], capture_output=True,
                          text=True, cwd=ROOT, env={"PYTHONPATH": str(ROOT), "PATH": "/usr/bin"},
                          check=False, timeout=60)


def test_rex_tree_prints_the_guards_the_runner_ticks(tmp_path: Path) -> None:
    """The printed tree names the five guards and never the "No guards fitted" placeholder."""
    done = _rex("tree", "--xml", str(tmp_path / "t.xml"))
    assert done.returncode == 0, done.stderr
    for guard in ("Read sensors", "Operator stop", "Gas below alarm", "Tools healthy",
                  "Danger zone clear"):
        assert guard in done.stdout
    assert "No guards fitted" not in done.stdout
    assert (tmp_path / "t.xml").read_text().startswith("<?xml")


def test_xml_is_btcpp_v4_and_mirrors_the_tree() -> None:
    """The XML parses; its nodes, in document order, are the tree's nodes in pre-order."""
    root = ticked_tree()
    doc = ET.fromstring(btcpp_xml(root))
    assert doc.tag == "root" and doc.get("BTCPP_format") == "4"
    tree = doc.find("BehaviorTree")
    assert tree is not None and tree.get("ID") == doc.get("main_tree_to_execute")
    elements = list(tree.iter())[1:]
    nodes = list(preorder(root))
    assert len(elements) == len(nodes)
    for element, (node, _) in zip(elements, nodes, strict=True):
        assert element.get("name") == node.name
        if kind_of(node) == "Decorator" and type(node).__name__ in BTCPP_DECORATORS:
            assert element.tag == BTCPP_DECORATORS[type(node).__name__]
        elif kind_of(node) in _CONTROL:
            assert element.tag == kind_of(node)
        else:  # compact form: the node type is the tag (BT.CPP needs it under reactive nodes)
            assert element.tag == type(node).__name__ and element.get("ID") is None
        assert len(element) == len(node.children)
    model = {(e.tag, e.get("ID")) for e in doc.find("TreeNodesModel") or []}
    leaves = {(kind_of(node), type(node).__name__) for node, _ in nodes
              if kind_of(node) in ("Action", "Condition")}
    assert model == leaves


def test_dot_is_top_down_with_a_legend_and_no_renamed_duplicates() -> None:
    """The dot names its graph, runs top-down, has a legend, and never suffixes names with '*'."""
    root = ticked_tree()
    text = dot_text(root)
    assert text.startswith('digraph "REX behaviour tree"') and "rankdir=TB" in text
    assert "cluster_legend" in text and "*" not in text
    assert text.count("Secondary enabled?") == 2  # both nodes, under their own names
    assert sum(line.strip().startswith("n") and "[label=" in line
               for line in text.splitlines()) == len(tree_shape(root))
