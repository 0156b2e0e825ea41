"""The machine digs down as an operator would when the rules ask: long strips, serpentine layers."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from rex_bt.knowledge.rulebook import load_rulebook, shipped_names
from rex_bt.machine import Machine, Prepared
from rex_bt.run.config import RunConfig
from rex_bt.run.runner import run_world
from rex_bt.world.geometry import Cuboid
from tests.safety_fixtures import paper

REPO = Path(__file__).resolve().parents[1]
LONG_IN_Y = Cuboid((0.3, 0.3, -0.2), (0.6, 1.2, 0.0))  # three times longer along y than x
DOMAIN = Cuboid((0.3, 0.3, -0.2), (0.6, 1.2, 1.0))  # the volume and the air above it


def _passes(serpentine: bool) -> Prepared:
    m = Machine(paper().spec, blend_waypoints=True, serpentine=serpentine)
    m.mount("secondary")
    s = paper().spec.tools.secondary
    prepared = m.prepare("secondary", LONG_IN_Y, "down", (s.reach_x_m, s.reach_y_m, s.reach_z_m),
                         [], [DOMAIN])
    assert isinstance(prepared, Prepared)
    return prepared


def test_a_long_volume_is_worked_in_strips_along_its_length() -> None:
    """Longer in y, passed moving: passes run along y, fewer and quicker, over the same volume."""
    raster, strips = _passes(False), _passes(True)
    assert len(strips.passes) < len(raster.passes)
    assert all(p.swept.size[1] > p.swept.size[0] for p in strips.passes)
    assert sum(p.swept.volume for p in strips.passes) == pytest.approx(LONG_IN_Y.volume)
    assert sum(p.duration_s for p in strips.passes) < sum(p.duration_s for p in raster.passes)


def test_only_keyhole_asks_for_serpentine_layers() -> None:
    """The paper's rulebook keeps its raster (its golden run), keyhole works serpentine."""
    asking = {n for n in shipped_names() if load_rulebook(n).motion.serpentine_layers}
    assert asking == {"keyhole"}


@pytest.mark.slow
def test_the_field_case_is_quicker_serpentine_and_as_exposed() -> None:
    """rex_field under keyhole: serpentine saves time, truly exposed, no strike."""
    keyhole = load_rulebook("keyhole")
    raster = dataclasses.replace(keyhole, motion=dataclasses.replace(keyhole.motion,
                                                                     serpentine_layers=False))
    world = REPO / "worlds/rex_field.yaml"
    fast, slow = (run_world(world, RunConfig(rules=r)) for r in (keyhole, raster))
    for result in (fast, slow):
        assert result.outcome == "exposed" and result.stats.strikes == 0
        assert result.stats.target_exposed_pct >= 95.0
    assert fast.stats.sim_time_s < slow.stats.sim_time_s - 20.0
