"""`rex run` imports only what a run uses: no plotting, Dask, web server, viewer or browser."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
HEAVY = ("matplotlib", "dask", "distributed", "tornado", "meshcat", "playwright", "PIL")


def test_run_keeps_heavy_packages_out() -> None:
    """A whole `rex run` of the paper example ends with none of the heavy packages loaded."""
    code = (
        "import contextlib, io, sys, rex_bt.cli\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        "    status = rex_bt.cli.main(['run', 'worlds/paper_example.yaml', '--json'])\n"
        f"heavy = sorted({{m for m in sys.modules if m.split('.')[0] in {HEAVY!r}}})\n"
        "print(status, heavy)\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT,
                          env={"PYTHONPATH": str(ROOT)}, check=True, timeout=120)
    assert done.stdout.strip() == "0 []"


LAZY = ("numpy", "pinocchio", "coal", "py_trees", "ruckig", "rex_bt.world_model")


def _loaded_after(argv: list[str]) -> str:
    """The status and the LAZY modules loaded once `rex ARGV` has run, as one printed line."""
    code = (
        "import contextlib, io, sys, rex_bt.cli\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        "    try:\n"
        f"        status = rex_bt.cli.main({argv!r})\n"
        "    except SystemExit as done:\n"
        "        status = done.code\n"
        f"lazy = sorted({{m for m in sys.modules if m in {LAZY!r} or m.split('.')[0] in "
        f"{LAZY!r}}})\n"
        "print(status, lazy)\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT,
                          env={"PYTHONPATH": str(ROOT)}, check=True, timeout=120)
    return done.stdout.strip()


def test_help_and_validate_load_no_numerics_or_trees() -> None:
    """`rex --help`, each command's --help and `rex validate` load no numpy, arm or py_trees."""
    for argv in (["--help"], ["run", "--help"], ["reach", "--help"], ["campaign", "--help"],
                 ["tree", "--help"], ["new-world", "--help"], ["report", "--help"],
                 ["validate", "worlds/paper_example.yaml"]):
        assert _loaded_after(argv) == "0 []", argv
