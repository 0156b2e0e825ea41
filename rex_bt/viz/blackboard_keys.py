"""The blackboard keys each kind of leaf reads and writes, for the tree's node panel."""

from __future__ import annotations

from py_trees.common import Access

from rex_bt.behaviours.base import RexBehaviour


def _subclasses(cls: type) -> list[type]:
    out: list[type] = []
    sub: type
    for sub in cls.__subclasses__():
        out += [sub, *_subclasses(sub)]
    return out


def blackboard_keys() -> dict[str, dict[str, list[str]]]:
    """{class name: {"reads": [...], "writes": [...]}} for every leaf class that uses keys."""
    import rex_bt.run.trees  # noqa: F401  (imports every leaf of the tree, so all are known)

    out: dict[str, dict[str, list[str]]] = {}
    for cls in _subclasses(RexBehaviour):
        keys = getattr(cls, "BLACKBOARD", {})
        if not keys:
            continue
        out[cls.__name__] = {
            "reads": sorted(k for k, a in keys.items() if a == Access.READ),
            "writes": sorted(k for k, a in keys.items() if a != Access.READ),
        }
    return out
