"""The planning kernels' public functions document their Args, Returns and Raises.

The same rule as tests/test_docstrings.py's seams, for the blend, clearance and IK modules.
"""

from __future__ import annotations

from pathlib import Path

from test_docstrings import missing_sections

ROOT = Path(__file__).resolve().parent.parent
KERNELS = ("robot/blend.py", "robot/blend_search.py", "robot/clearance.py", "robot/culling.py",
           "robot/ik.py")


def test_the_planning_kernels_document_their_functions() -> None:
    """No public function of the blend, clearance or IK lacks a section it needs."""
    gaps = {name: missing_sections((ROOT / name).read_text()) for name in KERNELS}
    assert {f: g for f, g in gaps.items() if g} == {}
