"""The wheel `pip install .` builds carries every package of the source tree (README command 1)."""

from __future__ import annotations

import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_every_source_package_is_listed_in_pyproject() -> None:
    """A package folder missing from [tool.setuptools] packages would be left out of the wheel."""
    listed = set(tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
                 ["packages"])
    on_disk = {".".join(p.parent.relative_to(ROOT).parts)
               for top in ("rex_bt", "robot") for p in (ROOT / top).rglob("__init__.py")}
    assert on_disk - listed == set()
