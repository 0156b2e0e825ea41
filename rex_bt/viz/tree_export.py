"""The behaviour tree written out: Graphviz dot (top-down, a legend) and BehaviorTree.CPP v4 XML.

Both walk `tree_shape` (pre-order, the viewers' order), so nodes are told apart by their index,
never by a renamed duplicate (py_trees' own dot export appends `*` to repeated names). The XML
opens in Groot2: a `<root BTCPP_format="4">` with one `<BehaviorTree ID="REX">`, composites as
Sequence / ReactiveSequence / Fallback / ReactiveFallback, leaves as `<Action ID=...>` or
`<Condition ID=...>` named by their py_trees name, and a `<TreeNodesModel>` of the leaf types.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

from py_trees.behaviour import Behaviour

from rex_bt.record.tree_data import TreeNode, tree_shape

TREE_ID = "REX"
_STYLE = {  # kind -> (shape, fill, the word shown under the name)
    "ReactiveSequence": ("box", "#d8e8ff", "reactive sequence"),
    "Sequence": ("box", "#eef4ff", "sequence (memory)"),
    "ReactiveFallback": ("octagon", "#ffe8c8", "reactive fallback"),
    "Fallback": ("octagon", "#fff4e4", "fallback (memory)"),
    "Parallel": ("parallelogram", "#eeeeee", "parallel"),
    "Decorator": ("diamond", "#eeeeee", "decorator"),
    "Condition": ("ellipse", "#e4f6e4", "condition"),
    "Action": ("box", "#ffffff", "action"),
}
_ROUNDED = {"Action"}


def _quote(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def _dot_node(node_id: str, label: str, kind: str) -> str:
    shape, fill, _ = _STYLE.get(kind, _STYLE["Action"])
    style = "filled,rounded" if kind in _ROUNDED else "filled"
    return (f"  {node_id} [label={_quote(label)}, shape={shape}, style={_quote(style)}, "
            f"fillcolor={_quote(fill)}];")


def dot_text(root: Behaviour, title: str = "REX behaviour tree") -> str:
    """Graphviz source: top-down, one node per tree node, a legend of the node kinds."""
    nodes = tree_shape(root)
    lines = [f"digraph {_quote(title)} {{",
             "  graph [rankdir=TB, fontname=\"Helvetica\", fontsize=14, nodesep=0.15, "
             f"ranksep=0.45, labelloc=t, label={_quote(title)}];",
             "  node [fontname=\"Helvetica\", fontsize=12, margin=\"0.08,0.04\", height=0.3];",
             "  edge [arrowsize=0.6];"]
    for n in nodes:
        label = n.name if n.kind in ("Action", "Condition") else f"{n.name}\n{_STYLE[n.kind][2]}"
        lines.append(_dot_node(f"n{n.index}", label, n.kind))
    lines += _edges(nodes)
    lines.append("  subgraph cluster_legend {")
    lines.append("    label=\"legend\"; fontsize=12; style=dashed;")
    kinds = [k for k in _STYLE if any(n.kind == k for n in nodes)]
    for i, kind in enumerate(kinds):
        lines.append("  " + _dot_node(f"legend{i}", _STYLE[kind][2], kind))
    for a, b in zip(range(len(kinds)), range(1, len(kinds)), strict=False):
        lines.append(f"    legend{a} -> legend{b} [style=invis];")
    lines.append("  }")
    lines.append("}")
    return "\n".join(lines) + "\n"


def _edges(nodes: list[TreeNode]) -> list[str]:
    """Parent -> child edges; a composite with only leaves stacks them in a column under it.

    Laid side by side, the tree's 30-odd leaves make a strip ten times wider than high; in
    columns (invisible edges chain the leaves, the real edges do not rank them) it is compact.
    """
    children: dict[int, list[int]] = {}
    for n in nodes:
        if n.parent >= 0:
            children.setdefault(n.parent, []).append(n.index)
    out: list[str] = []
    for parent, kids in children.items():
        column = len(kids) > 1 and all(k not in children for k in kids)
        for k, kid in enumerate(kids):
            extra = " [constraint=false]" if column and k > 0 else ""
            out.append(f"  n{parent} -> n{kid}{extra};")
            if column and k > 0:
                out.append(f"  n{kids[k - 1]} -> n{kid} [style=invis, weight=10];")
    return out


# py_trees decorators that BehaviorTree.CPP has built in; any other is a custom <Decorator ID=...>
BTCPP_DECORATORS = {"Inverter": "Inverter", "Retry": "RetryUntilSuccessful"}


def _is_custom(node: TreeNode) -> bool:
    return node.kind in ("Action", "Condition") or (
        node.kind == "Decorator" and node.cls not in BTCPP_DECORATORS)


def _element(node: TreeNode, parent: ET.Element) -> ET.Element:
    if _is_custom(node):
        return ET.SubElement(parent, node.kind, {"ID": node.cls, "name": node.name})
    if node.kind == "Decorator":
        return ET.SubElement(parent, BTCPP_DECORATORS[node.cls], {"name": node.name})
    tag = node.kind if node.kind != "Parallel" else node.cls
    return ET.SubElement(parent, tag, {"name": node.name})


def btcpp_xml(root: Behaviour) -> str:
    """The tree as BehaviorTree.CPP v4 XML (Groot2 opens it)."""
    nodes = tree_shape(root)
    doc = ET.Element("root", {"BTCPP_format": "4", "main_tree_to_execute": TREE_ID})
    tree = ET.SubElement(doc, "BehaviorTree", {"ID": TREE_ID})
    elements: list[ET.Element] = []
    for n in nodes:
        elements.append(_element(n, tree if n.parent < 0 else elements[n.parent]))
    model = ET.SubElement(doc, "TreeNodesModel")
    seen: set[tuple[str, str]] = set()
    for n in nodes:
        if _is_custom(n) and (n.kind, n.cls) not in seen:
            seen.add((n.kind, n.cls))
            ET.SubElement(model, n.kind, {"ID": n.cls})
    ET.indent(doc)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(doc, encoding="unicode") + "\n"
