"""Each guard, tick by tick: the running leaf halts within one tick, the arm stops, the outcome."""

from __future__ import annotations

import threading

import numpy as np
import py_trees
from py_trees.common import Status

from rex_bt.interface import SiteSensors
from rex_bt.machine import Machine
from rex_bt.record.events import EventBus
from rex_bt.run.build import build_context
from rex_bt.run.config import RunConfig
from rex_bt.safety.guards import ToolHealth
from rex_bt.safety.operator import Operator
from tests.safety_fixtures import commanded_q, paper, run_with, stats_without_time, unbroken


def _halt_tick(rec, guard: str, state: str) -> int:
    tick = rec.of("guard", guard=guard, state=state)[0].tick
    return tick


def _assert_leaf_halted_in(rec, tick: int) -> None:
    """The running command got its terminate in `tick`, and the arm stopped on its motion."""
    halts = [e for e in rec.of("halt") if "arm_q" in e.data]
    assert halts and halts[0].tick == tick
    reports = [e for e in rec.of("report", halted=True) if e.tick == tick]
    assert reports, "the ground's report of the halted command comes back in the same tick"
    halt = halts[0]
    before = [e for e in rec.events if e.t_s <= halt.t_s and e.tick <= tick]
    np.testing.assert_allclose(halt.data["arm_q"], commanded_q(before, halt.t_s), atol=2e-3)
    later = [e for e in rec.events if e.tick == tick and e.kind == "command"]
    assert not later, "nothing is sent in the tick of the halt"


def test_operator_stop_halts_running_leaf_within_one_tick_and_ends_halted() -> None:
    """An operator stop halts the running command in the same tick and the run ends halted."""
    result, rec = run_with(["stop@300s"])
    tick = _halt_tick(rec, "Operator stop", "halted")
    _assert_leaf_halted_in(rec, tick)
    assert rec.of("safe_state", stowed=True)
    assert result.outcome == "halted"
    assert result.reason == "operator stop: stop@300s (injected operator stop)"


def test_operator_resume_reaches_the_unbroken_statistics() -> None:
    """A Stop pressed mid-run and then Resume ends like the unbroken run, apart from the time."""
    operator = Operator()
    pressed: list[float] = []

    def press(ctx) -> None:  # type: ignore[no-untyped-def]
        if not pressed and ctx.clock_s > 300:
            pressed.append(ctx.clock_s)
            operator.stop()
            threading.Timer(0.05, operator.resume).start()

    result, rec = run_with([], operator=operator, on_tick=press)
    assert rec.of("resume") and pressed
    expected = stats_without_time(unbroken())
    got = stats_without_time(result)
    interrupted = len([e for e in rec.of("halt") if "arm_q" in e.data])
    assert got.pop("passed") == expected.pop("passed") + 3 * interrupted  # halt, report, re-send
    assert got == expected and result.outcome == unbroken().outcome


def test_perimeter_pauses_then_resumes_to_the_same_statistics() -> None:
    """A person in the zone pauses all motion while time passes; the run ends as without them."""
    result, rec = run_with(["person@300s-420s"])
    tick = _halt_tick(rec, "Danger zone clear", "paused")
    _assert_leaf_halted_in(rec, tick)
    paused = [e for e in rec.events if 300 <= e.t_s < 420]
    assert not [e for e in paused if e.kind in ("command", "motion") and e.tick > tick]
    assert rec.of("guard", guard="Danger zone clear", state="ok")[-1].t_s >= 420
    assert rec.of("command", resent=True), "the interrupted command is re-sent"
    expected = stats_without_time(unbroken())
    got = stats_without_time(result)
    assert got.pop("passed") == expected.pop("passed") + 3
    assert got == expected and result.outcome == unbroken().outcome
    assert result.stats.sim_time_s >= unbroken().stats.sim_time_s + 100


def test_gas_over_alarm_aborts_stows_and_ends_halted_with_the_reading() -> None:
    """Gas over the rulebook's 1000 ppm halts the command in that tick and stows the arm."""
    result, rec = run_with(["gas@300s"])
    tick = _halt_tick(rec, "Gas below alarm", "halted")
    _assert_leaf_halted_in(rec, tick)
    safe = rec.of("safe_state")[0]
    stow = [e for e in rec.of("motion") if e.t_s >= safe.t_s and e.tick == tick]
    q_stow = Machine(paper().spec).arm.q_stow
    assert stow and np.allclose(stow[-1].data["q"][-1], q_stow, atol=1e-6), "stowed at the end"
    assert result.outcome == "halted"
    assert result.reason.startswith("gas ") and "over the 1000 ppm alarm" in result.reason
    halted = rec.of("guard", guard="Gas below alarm", state="halted")
    assert halted and halted[0].data["detail"] == result.reason  # the event says why, too


def test_primary_fault_hands_the_primary_work_to_the_air_knife() -> None:
    """A failed primary stops its command; the air knife carries on the primary's work (rule)."""
    result, rec = run_with(["primary_fault@300s"])
    tick = _halt_tick(rec, "Tools healthy", "degraded")
    assert any(e.tick in (tick - 1, tick) for e in rec.of("report", halted=True))
    after = [e for e in rec.of("command") if e.t_s >= 300]
    assert after and all(e.data["tool"] != "primary" for e in after)
    assert "secondary" in {e.data["tool"] for e in after}
    assert result.outcome != "halted"


def test_whole_scanner_fault_stops_the_run() -> None:
    """With every scanner sensor failed the rule is stop: the run ends halted, saying why."""
    result, rec = run_with(["scanner_fault@0s"])
    assert result.outcome == "halted"
    assert result.reason == "scanner failed during scan (health.scanner: stop)"
    assert rec.of("guard", guard="Tools healthy", state="halted", detail=result.reason)


def test_one_failed_sensor_scans_on_with_the_others() -> None:
    """One failed scanner sensor is no halt: the scan carries on with the remaining sensors."""
    result, rec = run_with(["scanner_fault@0s:magnetometer"])
    assert result.outcome != "halted"
    assert any("magnetometer: failed" in e.data["faults"] for e in rec.of("report", kind="scan"))
    assert rec.of("guard", guard="Tools healthy", state="degraded")


def _health_guard(path: str, faults: tuple[str, ...], rules_override: dict[str, str] | None = None):
    ctx, _ = build_context(paper(), RunConfig(), EventBus())
    guard = ToolHealth()
    guard.setup(context=ctx)
    ctx.path = path
    ctx.safety.reading = SiteSensors(0.0, False, faults)
    guard.tick_once()
    return guard.status, ctx


def test_air_knife_fault_with_work_left_stops() -> None:
    """A failed air knife during secondary work stops the run (health.secondary: stop)."""
    status, ctx = _health_guard("secondary", ("secondary",))
    assert status == Status.FAILURE
    assert ctx.safety.halt_reason == "secondary failed during secondary (health.secondary: stop)"


def test_primary_and_air_knife_both_failed_stops() -> None:
    """With the primary failed and no healthy air knife to fall back on, the rule becomes stop."""
    status, ctx = _health_guard("primary", ("primary", "secondary"))
    assert status == Status.FAILURE and ctx.safety.halt_kind == "health"


def test_a_fault_of_an_idle_tool_does_not_stop_the_activity() -> None:
    """A primary fault during scanning leaves the scan alone."""
    status, _ = _health_guard("scan", ("primary",))
    assert status == Status.SUCCESS


def test_guards_sit_in_the_reactive_safety_node() -> None:
    """The runner's tree has the five guards, in order, in the reactive `Safety guards` sequence."""
    from rex_bt.run.trees import create_rex_tree
    from rex_bt.safety.guards import create_guards

    root = create_rex_tree(create_guards())
    node = root.children[0]
    assert node.name == "Safety guards" and not node.memory
    assert [c.name for c in node.children] == [
        "Read sensors", "Operator stop", "Gas below alarm", "Tools healthy", "Danger zone clear"]
    assert isinstance(root, py_trees.composites.Sequence) and not root.memory
