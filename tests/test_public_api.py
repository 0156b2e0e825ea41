"""The package's public names: the example in docs/ARCHITECTURE.md runs, and imports stay light."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

import rex_bt

ROOT = Path(__file__).resolve().parent.parent


def _example() -> str:
    text = (ROOT / "docs" / "ARCHITECTURE.md").read_text()
    section = text[text.index("## From Python"):]
    found = re.search(r"```python\n(.*?)```", section, re.S)
    assert found is not None
    return found.group(1)


def test_the_documented_example_runs(capsys: pytest.CaptureFixture[str]) -> None:
    """The ten lines in the architecture page run a world and print its outcome and steps."""
    code = _example()
    assert len(code.strip().splitlines()) <= 10
    exec(compile(code, "ARCHITECTURE.md", "exec"), {})  # our own documentation's code
    out = capsys.readouterr().out
    assert out.startswith("exposed ") and "target truly exposed" in out


def test_every_exported_name_resolves() -> None:
    """Each name in __all__ is importable from rex_bt (a typo would raise AttributeError)."""
    for name in rex_bt.__all__:
        assert getattr(rex_bt, name) is not None
    with pytest.raises(AttributeError):
        _ = rex_bt.no_such_name  # type: ignore[attr-defined]


def test_importing_the_package_loads_no_planner() -> None:
    """`import rex_bt` imports neither numpy nor pinocchio: the names load on first use."""
    code = ("import sys, rex_bt; "
            "print(sorted(m for m in ('numpy', 'pinocchio') if m in sys.modules))")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          check=True, cwd=ROOT)
    assert done.stdout.strip() == "[]"
