"""The URDF generator writes exactly the checked-in `urdf/rex_arm.urdf` (its joints a table)."""

from __future__ import annotations

import importlib.util
from pathlib import Path

URDF = Path(__file__).resolve().parents[1] / "urdf"


def test_generator_reproduces_the_checked_in_urdf() -> None:
    """`generate_rex_arm.build()` is byte for byte the file robot.model loads."""
    spec = importlib.util.spec_from_file_location("generate_rex_arm", URDF / "generate_rex_arm.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    assert module.build() == (URDF / "rex_arm.urdf").read_text()
    assert [j[0] for j in module.ARM_JOINTS] == [
        "slew", "boom_lift", "stick_fold", "telescope_extend", "wrist_pitch", "wrist_yaw",
        "tool_roll"]
