"""Properties of whole runs over random worlds from the world generator (`rex new-world`)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pytest

from rex_bt.record.events import Event
from rex_bt.run.config import RunConfig
from rex_bt.run.runner import run_scenario
from rex_bt.world.geometry import Cuboid
from rex_bt.world.scenario import load_scenario_text
from rex_bt.world.worldgen import generate_world_text
from robot.model import ARM_LINKS

SEEDS = (3, 11, 17, 29)
MAX_TICKS = 20_000
SOIL_SLACK_M = 0.03  # a link origin may sit this far into soil it is cutting (the cutter's reach)


def _box(d: dict[str, float]) -> Cuboid:
    return Cuboid((d["min_x"], d["min_y"], d["min_z"]), (d["max_x"], d["max_y"], d["max_z"]))


@dataclass
class Watcher:
    """Listens to a run: what the supervisor knew, what it commanded, where the arm went."""

    ground: Any = None
    arm: Any = None
    known: dict[str, Cuboid] = field(default_factory=dict)
    violations: list[str] = field(default_factory=list)
    swept_now: list[Cuboid] = field(default_factory=list)
    removed: Any = None

    def attach(self, scenario: Any, ground: Any, truth: Any, arm: Any) -> None:
        """Read-only handles on the ground's truth (for the soil) and the arm model (for FK)."""
        self.ground, self.arm = truth, arm

    def __call__(self, event: Event) -> None:
        """Take one event."""
        d = event.data
        if event.kind == "world_model" and "bounds" in d:
            self.known[d["name"]] = _box(d["bounds"]).inflated(d.get("uncertainty_m", 0.0))
        elif event.kind == "command":
            self.removed = self.ground.soil.removed_mask
            self.swept_now = [_box(d["volume"])]
            if d["tool"] == "primary":
                volume = _box(d["volume"])
                for name, envelope in self.known.items():
                    if volume.overlaps(envelope):
                        self.violations.append(f"primary command into known {name}")
        elif event.kind == "motion" and self.removed is not None:
            self._check_motion(d)

    def _check_motion(self, d: dict[str, Any]) -> None:
        """Every arm link's origin is above ground or in excavated space (tools may cut)."""
        soil = self.ground.soil
        for q in d["q"][:: max(1, len(d["q"]) // 8)]:
            for link in ARM_LINKS:
                p = self.arm.frame_pose_in_site(np.array(q), link).translation
                if p[2] >= -SOIL_SLACK_M or any(
                    s.inflated(SOIL_SLACK_M).contains_point(p) for s in self.swept_now
                ):
                    continue
                idx = np.floor((p - np.array(soil.origin_m)) / soil.resolution_m).astype(int)
                inside = all(0 <= idx[k] < soil.shape[k] for k in range(3))
                if not inside or not self.removed[tuple(idx)]:
                    self.violations.append(f"{link} in soil at {np.round(p, 3)}")
                    return


@pytest.mark.parametrize("seed", SEEDS)
def test_random_world_runs_keep_every_promise(seed: int) -> None:
    """A random run terminates and keeps every promise (known objects, free space, %, JSON)."""
    text = generate_world_text(seed, obstructions=2)
    scenario = load_scenario_text(text, f"random_{seed}.yaml")
    watcher = Watcher()
    result = run_scenario(scenario, RunConfig(seed=seed, max_ticks=MAX_TICKS), listeners=[watcher])
    assert result.outcome in ("exposed", "not_found", "unreachable"), result.reason
    assert result.stats.ticks < MAX_TICKS
    assert watcher.violations == []
    soil = watcher.ground.soil
    excavated_pct = 100.0 * soil.excavated_m3 / soil.site_volume_m3
    assert result.stats.excavated_pct == pytest.approx(excavated_pct, abs=1e-9)
    again = run_scenario(load_scenario_text(text, f"random_{seed}.yaml"), RunConfig(seed=seed))
    assert again.as_json() == result.as_json()
