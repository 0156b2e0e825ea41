"""`rex tree [--dot FILE] [--xml FILE]`: the behaviour tree a run ticks, guards included.

Built as the runner builds it (`create_rex_tree(create_guards())`), printed without running.
`--dot` writes Graphviz (top-down, with a legend); `--xml` writes BehaviorTree.CPP v4 XML for
Groot2.
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

from rex_bt.errors import RexError

if TYPE_CHECKING:  # py_trees only when a tree is built, not for `rex --help`
    import py_trees

IMAGE_FORMATS = ("png", "svg", "pdf")


def register(subparsers: Any) -> None:
    """Add `rex tree`."""
    parser = subparsers.add_parser("tree", help="print the behaviour tree", description=__doc__)
    parser.add_argument("--dot", metavar="FILE", default=None,
                        help="also write the tree as Graphviz: .dot text, or .png/.svg/.pdf "
                             "(these need Graphviz's `dot` on PATH); - for stdout")
    parser.add_argument("--xml", metavar="FILE", default=None,
                        help="also write the tree as BehaviorTree.CPP v4 XML (opens in Groot2); "
                             "- for stdout")
    parser.add_argument("--no-guards", action="store_true",
                        help="leave out the safety guards (as `run_scenario(guards=False)`)")
    parser.add_argument("--ascii", action="store_true", help="ASCII instead of Unicode")
    parser.set_defaults(func=run)


def ticked_tree(guards: bool = True) -> py_trees.behaviour.Behaviour:
    """The tree exactly as `run_scenario` builds it."""
    from rex_bt.run.trees import create_rex_tree
    from rex_bt.safety.guards import create_guards

    return create_rex_tree(create_guards() if guards else ())


def _write_text(path: Path, text: str) -> None:
    try:
        path.write_text(text, encoding="utf-8")
    except OSError as err:
        raise RexError(f"{path}: cannot write: {err.strerror}") from err


def write_dot(root: py_trees.behaviour.Behaviour, path: Path) -> None:
    """Write dot text, or render it with Graphviz's `dot` for image suffixes."""
    from rex_bt.viz.tree_export import dot_text

    text = dot_text(root)
    fmt = path.suffix.lower().lstrip(".")
    try:
        if fmt not in IMAGE_FORMATS:
            _write_text(path, text)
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
    """Write the exports first (a failure prints nothing), then print the tree.

    `-` as FILE writes that export to stdout alone (no tree text around it, so it pipes);
    each "wrote FILE" line goes to stderr, never into the text on stdout.
    """
    if args.dot == "-" and args.xml == "-":
        raise RexError("rex tree: --dot - and --xml - cannot both write to stdout")
    import py_trees

    from rex_bt.viz.tree_export import btcpp_xml, dot_text

    root = ticked_tree(guards=not args.no_guards)
    if args.dot == "-":
        sys.stdout.write(dot_text(root))
    elif args.dot:
        write_dot(root, Path(args.dot))
        print(f"wrote {args.dot}", file=sys.stderr)
    if args.xml == "-":
        sys.stdout.write(btcpp_xml(root))
    elif args.xml:
        _write_text(Path(args.xml), btcpp_xml(root))
        print(f"wrote {args.xml}", file=sys.stderr)
    if "-" in (args.dot, args.xml):
        return 0
    render = py_trees.display.ascii_tree if args.ascii else py_trees.display.unicode_tree
    print(render(root))
    from rex_bt.run.trees import blackboard_access

    print("Blackboard (each run's own namespace): key - written by; read by")
    for key, (writers, readers) in blackboard_access(root).items():
        print(f"  {key:<13}{', '.join(writers) or '-'}; {', '.join(readers) or '-'}")
    return 0
