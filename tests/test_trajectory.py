"""Commands carry their joint trajectory; the ground reports the joints; the two must agree."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from rex_bt.interface import JointState, MonitoredGround, TimedMotion, WorkPass
from rex_bt.run.build import simulated_ground
from rex_bt.run.config import RunConfig
from rex_bt.run.runner import run_scenario
from rex_bt.trajectory import pose_along, sample, then
from rex_bt.world.geometry import Cuboid
from rex_bt.world.scenario import load_scenario
from rex_bt.world.scenario_types import Scenario

ROOT = Path(__file__).resolve().parent.parent
BOX = Cuboid((0.0, 0.0, 0.0), (1.0, 1.0, 1.0))
MOVE = TimedMotion("primary", 2.0, (0.0, 1.0, 2.0), ((0.0, 0.0), (1.0, 0.5), (2.0, 1.0)))


def test_a_motion_is_sampled_between_its_samples_and_held_at_its_end() -> None:
    """Half-way between samples is half-way between joints; past the end, the end."""
    assert np.allclose(sample(MOVE, 0.5), (0.5, 0.25))
    assert np.allclose(sample(MOVE, 9.0), (2.0, 1.0))


def test_a_pass_rests_at_its_motion_end_while_the_tool_cuts() -> None:
    """Within a pass longer than its motion the arm holds the motion's end; then the next pass."""
    back = TimedMotion("primary", 1.0, (0.0, 1.0), ((2.0, 1.0), (0.0, 0.0)))
    passes = (WorkPass(BOX, 5.0, MOVE), WorkPass(BOX, 1.0, back))
    assert np.allclose(pose_along(passes, 4.0), (2.0, 1.0))
    assert np.allclose(pose_along(passes, 5.5), (1.0, 0.5))
    assert np.allclose(pose_along(passes, 60.0), (0.0, 0.0))
    assert pose_along((WorkPass(BOX, 1.0),), 0.5) is None


def test_then_joins_two_motions_end_to_start() -> None:
    """The second motion's times follow the first's duration."""
    joined = then(MOVE, MOVE)
    assert joined.duration_s == 4.0 and joined.times_s[-1] == 4.0 and len(joined.q) == 6


class _Drifting:
    """A ground whose encoders read 0.01 rad off on the first joint (a slipped arm)."""

    def __init__(self, ground: MonitoredGround) -> None:
        self.inner = ground

    def __getattr__(self, name: str) -> object:
        return getattr(self.inner, name)

    def joint_state(self) -> JointState | None:
        state = self.inner.joint_state()
        if state is None:
            return None
        return JointState(state.t_s, (state.q[0] + 0.01, *state.q[1:]))


def _paper() -> Scenario:
    return load_scenario(ROOT / "worlds" / "paper_example.yaml")


def test_the_simulated_arm_is_where_the_supervisor_commanded() -> None:
    """A paper run ends exposed: after every command the ground's joints agree (else a fault)."""
    result = run_scenario(_paper(), RunConfig(rules="paper1985"))
    assert result.outcome == "exposed" and result.stats.target_exposed_pct == 100.0


def test_an_arm_that_is_not_where_it_was_commanded_halts_the_run() -> None:
    """Joints reported off the commanded ones are a fault: the run halts and says why."""
    config = RunConfig(rules="paper1985",
                       ground=lambda world, seed: _Drifting(simulated_ground(world, seed)))
    result = run_scenario(_paper(), config)
    assert result.outcome == "halted"
    assert "the arm is not where it was commanded" in result.reason
    assert result.stats.strikes == 0
