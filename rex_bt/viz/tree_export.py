"""The behaviour tree written out: Graphviz dot (top-down, a legend) and BehaviorTree.CPP v4 XML.

Both walk `tree_shape` (pre-order, the viewers' order), so nodes are told apart by their index,
never by a renamed duplicate (py_trees' own dot export appends `*` to repeated names). The XML
builds and ticks in BehaviorTree.CPP 4.8 and opens in Groot2: a `<root BTCPP_format="4">` with
one `<BehaviorTree ID="REX">`, composites as Sequence / ReactiveSequence / Fallback /
ReactiveFallback, leaves in the compact form (`<Plan name="Plan scan" activity="scan"/>`) with
their input ports, every retry with its `num_attempts`, and a `<TreeNodesModel>` of the leaf types
with their ports' types.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

from py_trees.behaviour import Behaviour

from rex_bt.record.tree_data import TreeNode, preorder, tree_shape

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


# py_trees decorators that BehaviorTree.CPP has built in; any other is a custom decorator
BTCPP_DECORATORS = {"Inverter": "Inverter", "Retry": "RetryUntilSuccessful"}
PORT_TYPE = "std::string"
# the input ports a leaf declares: port -> (the py_trees attribute it shows, its description)
PORTS: dict[str, tuple[str, str]] = {
    "activity": ("activity", "the activity this leaf serves: start | preplan | scan | primary | "
                             "secondary | stop"),
    "alternative": ("kind", "the knowledge's alternative it tries (rex_bt.knowledge.fallbacks)"),
}


def _is_custom(node: TreeNode) -> bool:
    return node.kind in ("Action", "Condition") or (
        node.kind == "Decorator" and node.cls not in BTCPP_DECORATORS)


def ports_of(node: Behaviour) -> dict[str, str]:
    """The input ports of a leaf and their values (`activity`, `alternative`), as XML attributes."""
    out: dict[str, str] = {}
    for port, (attribute, _) in PORTS.items():
        value = getattr(node, attribute, None)
        if isinstance(value, str) and not node.children:
            out[port] = value
    return out


def _element(node: TreeNode, behaviour: Behaviour, parent: ET.Element) -> ET.Element:
    # Compact form (the node type as the tag) for every custom node: BT.CPP checks the children
    # of a ReactiveSequence by tag, and refuses <Condition ID=...> there ("Unknown node type").
    if _is_custom(node):
        return ET.SubElement(parent, node.cls, {"name": node.name, **ports_of(behaviour)})
    if node.kind == "Decorator":
        attributes = {"name": node.name}
        if node.cls == "Retry":  # py_trees fails on the nth failure: n attempts in all
            attributes["num_attempts"] = str(int(getattr(behaviour, "num_failures", 1)))
        return ET.SubElement(parent, BTCPP_DECORATORS[node.cls], attributes)
    tag = node.kind if node.kind != "Parallel" else node.cls
    return ET.SubElement(parent, tag, {"name": node.name})


def _model(nodes: list[TreeNode], behaviours: list[Behaviour], doc: ET.Element) -> None:
    """The TreeNodesModel: each custom node type once, with its typed input ports."""
    model = ET.SubElement(doc, "TreeNodesModel")
    types: dict[str, tuple[str, set[str]]] = {}
    for n, b in zip(nodes, behaviours, strict=True):
        if _is_custom(n):
            types.setdefault(n.cls, (n.kind, set()))[1].update(ports_of(b))
    for cls, (kind, ports) in types.items():
        element = ET.SubElement(model, kind, {"ID": cls})
        for port in sorted(ports):
            ET.SubElement(element, "input_port", {"name": port, "type": PORT_TYPE}).text = (
                PORTS[port][1])


def btcpp_xml(root: Behaviour) -> str:
    """The tree as BehaviorTree.CPP v4 XML: BT.CPP 4.8 builds and ticks it; Groot2 opens it."""
    nodes = tree_shape(root)
    behaviours = [b for b, _ in preorder(root)]
    doc = ET.Element("root", {"BTCPP_format": "4", "main_tree_to_execute": TREE_ID})
    tree = ET.SubElement(doc, "BehaviorTree", {"ID": TREE_ID})
    elements: list[ET.Element] = []
    for n, b in zip(nodes, behaviours, strict=True):
        elements.append(_element(n, b, tree if n.parent < 0 else elements[n.parent]))
    _model(nodes, behaviours, doc)
    ET.indent(doc)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(doc, encoding="unicode") + "\n"
