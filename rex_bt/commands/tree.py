"""`rex tree [--dot FILE]`: the supervisor's behaviour tree, printed without running anything."""

from __future__ import annotations

import argparse
import shutil
import subprocess
from pathlib import Path
from typing import Any

import py_trees

from rex_bt.errors import RexError

IMAGE_FORMATS = ("png", "svg", "pdf")


def register(subparsers: Any) -> None:
    """Add `rex tree`."""
    parser = subparsers.add_parser("tree", help="print the behaviour tree", description=__doc__)
    parser.add_argument("--dot", metavar="FILE", default=None,
                        help="also write the tree as Graphviz: .dot text, or .png/.svg/.pdf "
                             "(these need Graphviz's `dot` on PATH)")
    parser.add_argument("--ascii", action="store_true", help="ASCII instead of Unicode")
    parser.set_defaults(func=run)


def dot_text(root: py_trees.behaviour.Behaviour) -> str:
    """Render the tree as Graphviz dot source."""
    return str(py_trees.display.dot_tree(root).to_string())


def write_dot(root: py_trees.behaviour.Behaviour, path: Path) -> None:
    """Write dot text, or render it with Graphviz's `dot` for image suffixes."""
    text = dot_text(root)
    fmt = path.suffix.lower().lstrip(".")
    try:
        if fmt not in IMAGE_FORMATS:
            path.write_text(text, encoding="utf-8")
            return
        dot = shutil.which("dot")
        if dot is None:
            raise RexError(f"{path}: writing .{fmt} needs Graphviz's `dot` program, which is "
                           f"not on PATH; install graphviz or write dot text instead "
                           f"({path.with_suffix('.dot')})")
        done = subprocess.run([dot, f"-T{fmt}", "-o", str(path)], input=text.encode(),
                              capture_output=True, check=False)
        if done.returncode != 0:
            raise RexError(f"{path}: dot failed: {done.stderr.decode(errors='replace').strip()}")
    except OSError as err:
        raise RexError(f"{path}: cannot write: {err.strerror}") from err


def run(args: argparse.Namespace) -> int:
    """Print the tree and optionally write it as Graphviz."""
    from rex_bt.trees import create_rex_tree

    root = create_rex_tree()
    render = py_trees.display.ascii_tree if args.ascii else py_trees.display.unicode_tree
    print(render(root))
    if args.dot:
        write_dot(root, Path(args.dot))
        print(f"wrote {args.dot}")
    return 0
