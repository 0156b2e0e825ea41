"""The machine's state is what happened: planning moves nothing, a halt leaves the halt pose."""

from __future__ import annotations

import numpy as np
import pytest

from rex_bt.machine import MOTION_SAMPLES_PER_S, Machine, Prepared
from rex_bt.record.events import EventBus
from rex_bt.run.build import build_context
from rex_bt.run.config import RunConfig
from rex_bt.world.geometry import Cuboid
from tests.safety_fixtures import paper

TILE = Cuboid((0.0, 0.0, -0.3), (0.6, 0.6, 0.0))  # a corner of the paper's site


def _scan(machine: Machine) -> Prepared:
    s = paper().spec.tools.scanner
    prepared = machine.prepare("scanner", TILE, "down", (s.head_x_m, s.head_y_m, s.standoff_m),
                               [], [])
    assert isinstance(prepared, Prepared)
    return prepared


@pytest.fixture(scope="module")
def machine() -> Machine:
    """The paper's machine with the scanner mounted."""
    m = Machine(paper().spec)
    m.mount("scanner")
    return m


def test_prepare_plans_without_moving_the_arm(machine: Machine) -> None:
    """After `prepare` the arm is where it was; `execute` puts it at the command's end."""
    before = machine.q.copy()
    prepared = _scan(machine)
    np.testing.assert_array_equal(machine.q, before)
    assert not np.allclose(prepared.q_end, before)
    machine.execute(prepared)
    np.testing.assert_array_equal(machine.q, prepared.q_end)
    machine.q = before


def test_a_halted_command_leaves_the_arm_at_the_halt_pose(machine: Machine) -> None:
    """`halt_at` puts the arm on its commanded motion at the halt time, not at the end."""
    before = machine.q.copy()
    prepared = _scan(machine)
    first = prepared.motions[0]
    t_s = first.duration_s / 2
    q = machine.halt_at(prepared, t_s)
    np.testing.assert_array_equal(q, machine.q)
    np.testing.assert_allclose(q, prepared.pose_at(t_s))
    assert not np.allclose(q, prepared.q_end, atol=1e-3)
    assert not np.allclose(q, before, atol=1e-3)  # it did move part of the way
    machine.q = before


def test_a_joint_move_is_recorded_like_every_motion(machine: Machine) -> None:
    """The return move is sampled and rounded as planned motions are (the old copy was not)."""
    start = machine.q.copy()
    target = start + np.array([0.3, -0.1, 0.1, 0.05, 0.1, 0.0, 0.0])[: len(start)]
    motion = machine.joint_move(target)
    assert motion is not None and machine.joint_move(start) is None
    np.testing.assert_array_equal(machine.q, start)  # only planned
    assert len(motion.times_s) == max(2, int(motion.duration_s * MOTION_SAMPLES_PER_S) + 1)
    assert all(t == round(t, 4) for t in motion.times_s)
    assert all(v == round(v, 5) for q in motion.q for v in q)
    np.testing.assert_allclose(motion.q[-1], target, atol=1e-5)


def test_spend_keeps_the_supervisors_and_the_grounds_clocks_equal() -> None:
    """Every `spend(dt)` advances the run's clock, the ground's and the event bus's together."""
    ctx, ground = build_context(paper(), RunConfig(), EventBus())
    for dt in (0.5, 2.25, 5.0, 1e-3):
        ctx.spend(dt)
        assert ctx.clock_s == pytest.approx(ground.now_s, abs=1e-12)
        assert ctx.bus.t_s == ctx.clock_s
    assert ctx.clock_s == pytest.approx(7.751)


def test_a_resent_command_halts_on_its_way_back_or_on_its_passes(machine: Machine) -> None:
    """A resent command's timeline is the move back, then the undone passes' own motions."""
    from rex_bt.interface import WorkPass

    before = machine.q.copy()
    prepared = _scan(machine)
    q_start = np.array(prepared.motions[0].q[0])
    machine.q = q_start + 0.2  # where a halt left the arm, away from the undone work
    back = machine.joint_move(q_start)
    assert back is not None
    first = prepared.passes[0]
    passes = (WorkPass(first.swept, first.duration_s + back.duration_s), *prepared.passes[1:])
    timeline = machine.resumed(back, passes, prepared.motions, q_start, prepared.q_end)
    assert timeline.duration_s == pytest.approx(prepared.duration_s + back.duration_s)
    np.testing.assert_allclose(machine.halt_at(timeline, 0.0), q_start + 0.2, atol=1e-5)
    t_s = back.duration_s + prepared.motions[0].duration_s / 2
    np.testing.assert_allclose(machine.halt_at(timeline, t_s),
                               prepared.pose_at(t_s - back.duration_s), atol=1e-9)
    unknown = machine.resumed(back, passes, (), q_start, prepared.q_end)  # from a state file
    np.testing.assert_allclose(machine.halt_at(unknown, t_s), q_start, atol=1e-5)
    machine.execute(timeline)
    np.testing.assert_array_equal(machine.q, prepared.q_end)
    machine.q = before
