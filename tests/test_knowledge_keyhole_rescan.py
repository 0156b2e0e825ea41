"""The rescan from the auger trench's floor: only where the head fits and the view pays."""

from __future__ import annotations

from types import SimpleNamespace
from typing import Any, cast

from rex_bt.knowledge.keyhole_rescan import floor_rescan
from rex_bt.knowledge.planning import ToolSizes
from rex_bt.world.geometry import Cuboid
from rex_bt.world_model.model import WorldModel

TOOLS = ToolSizes((0.3, 0.3, 0.15), (0.1, 0.1, 0.1), 0.15, scanner_head_m=(0.3, 0.3))
TARGET = SimpleNamespace(bounds=Cuboid((0.0, 0.9, -1.3), (2.0, 1.0, -1.2)), uncertainty_m=0.15)


def _model(floor_width_m: float, target: Any = TARGET) -> WorldModel:
    trench = SimpleNamespace(name="trench layer 2 / 2", region=Cuboid(
        (0.0, 1.0 - floor_width_m / 2, -1.0), (2.0, 1.0 + floor_width_m / 2, -0.5)))
    return cast(WorldModel, SimpleNamespace(
        target=target, completed=lambda activity=None: [trench]))


def test_a_wide_floor_close_above_a_loose_target_is_rescanned() -> None:
    """A floor the head fits with its margins, 20 cm above a target known to 15 cm: a rescan."""
    decision, why = floor_rescan(_model(0.7), TOOLS, 0.05)
    assert decision is not None and why == "" and decision.rule == "keyhole::rescan"
    assert decision.domain is not None and decision.domain.size[1] < 0.7  # inside the walls


def test_a_narrow_floor_says_the_head_does_not_fit() -> None:
    """A 0.5 m floor cannot hold a 0.3 m head with 0.15 m each side: no rescan, and why."""
    decision, why = floor_rescan(_model(0.5), TOOLS, 0.05)
    assert decision is None and "does not fit" in why


def test_no_rescan_when_the_view_would_not_tighten_enough() -> None:
    """A target already known to 1 cm gains less than the rulebook asks: no rescan, and why."""
    sharp = SimpleNamespace(bounds=TARGET.bounds, uncertainty_m=0.01)
    decision, why = floor_rescan(_model(0.7, sharp), TOOLS, 0.05)
    assert decision is None and "better" in why


def test_nothing_to_say_before_a_target_is_known() -> None:
    """No target yet: no rescan and no note."""
    assert floor_rescan(_model(0.7, None), TOOLS, 0.05) == (None, "")
