"""Every public function of the seams documents its Args, Returns and Raises (py_trees' style).

The seams: the interface and its neighbours, the wiring (`run/`), the grounds, the registries
and the machine (`robot/`). A function with parameters says what each is; one that returns
something says what; one with a `raise` says which errors and when.
"""

from __future__ import annotations

import ast
from fnmatch import fnmatch
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SEAMS = ("rex_bt/interface.py", "rex_bt/oracle.py", "rex_bt/trajectory.py", "rex_bt/run",
         "rex_bt/grounds", "robot", "rex_bt/world/sensor_registry.py")
# The speed work's modules (and robot/graze.py) gain their sections when that work has merged.
NOT_YET: tuple[str, ...] = ()  # seams still without sections (fnmatch patterns); none left


def _files() -> list[Path]:
    out: list[Path] = []
    for seam in SEAMS:
        path = ROOT / seam
        out += sorted(path.rglob("*.py")) if path.is_dir() else [path]
    return [p for p in out
            if not any(fnmatch(p.relative_to(ROOT).as_posix(), pattern) for pattern in NOT_YET)]


def _public(body: list[ast.stmt]) -> list[ast.FunctionDef]:
    found: list[ast.FunctionDef] = []
    for node in body:
        if isinstance(node, ast.ClassDef) and not node.name.startswith("_"):
            found += _public(node.body)
        elif isinstance(node, ast.FunctionDef) and not node.name.startswith("_"):
            found.append(node)
    return found


def missing_sections(source: str) -> list[str]:
    """Each public function of `source` lacking a section it needs, as `name: [sections]`."""
    out = []
    for fn in _public(ast.parse(source).body):
        doc = ast.get_docstring(fn) or ""
        params = [a for a in fn.args.args + fn.args.kwonlyargs if a.arg not in ("self", "cls")]
        returns = fn.returns is not None and not (
            isinstance(fn.returns, ast.Constant) and fn.returns.value is None)
        prop = any(isinstance(d, ast.Name) and d.id == "property" for d in fn.decorator_list)
        raises = any(isinstance(n, ast.Raise) for n in ast.walk(fn))
        need = [title for title, wanted in (("Args", bool(params)),
                                            ("Returns", returns and not prop),
                                            ("Raises", raises))
                if wanted and f"{title}:" not in doc]
        if need:
            out.append(f"{fn.name} (line {fn.lineno}): {need}")
    return out


def test_the_seams_document_their_functions() -> None:
    """No public function of the interface, the wiring or the grounds lacks a section."""
    gaps = {p.relative_to(ROOT).as_posix(): missing_sections(p.read_text()) for p in _files()}
    assert {f: g for f, g in gaps.items() if g} == {}


def test_a_missing_section_is_found() -> None:
    """A function that returns and raises, documented in one line, lacks both sections."""
    source = 'def f(x: int) -> int:\n    """One line."""\n    raise ValueError(x)\n'
    assert missing_sections(source) == ["f (line 1): ['Args', 'Returns', 'Raises']"]
