"""A resumed run digs as the unbroken one and takes its time plus `halt_overhead_s`, never less."""

from __future__ import annotations

import random
from functools import cache
from pathlib import Path

import pytest

from rex_bt.record.results import RunResult
from rex_bt.run.config import RunConfig
from rex_bt.run.runner import run_scenario
from rex_bt.run.state import load_state
from rex_bt.safety.faults import with_faults
from rex_bt.safety.operator import Operator
from tests.safety_fixtures import Recorder, paper, stats_without_time

STRATEGIES = ("element", "sequence", "volume")
HALTS_PER_STRATEGY = 2
TOLERANCE_S = 1e-6  # float sums in another order; the overhead itself is seconds


@cache
def unbroken_run(strategy: str) -> RunResult:
    """The paper's example with `strategy` and no fault."""
    return run_scenario(paper(), RunConfig(strategy=strategy))


def halt_times(strategy: str) -> list[float]:
    """Seeded random halt times inside the unbroken run (one seed per strategy)."""
    rng = random.Random(f"halt-{strategy}")
    end_s = unbroken_run(strategy).stats.sim_time_s
    return [round(rng.uniform(1.0, end_s - 1.0), 1) for _ in range(HALTS_PER_STRATEGY)]


def assert_same_dig_plus_overhead(resumed: RunResult, strategy: str) -> None:
    """Same outcome, steps and excavation; simulated time = unbroken + overhead, overhead >= 0."""
    unbroken = unbroken_run(strategy)
    assert (resumed.outcome, resumed.reason) == (unbroken.outcome, unbroken.reason)
    assert [s.rule for s in resumed.steps] == [s.rule for s in unbroken.steps]
    got, want = stats_without_time(resumed), stats_without_time(unbroken)
    got.pop("passed"), want.pop("passed")  # re-sent commands are counted again (README)
    assert got == want
    overhead = resumed.stats.halt_overhead_s
    assert overhead is not None and overhead >= 0.0
    assert resumed.stats.sim_time_s == pytest.approx(unbroken.stats.sim_time_s + overhead,
                                                     abs=TOLERANCE_S)
    assert resumed.stats.sim_time_s >= unbroken.stats.sim_time_s - TOLERANCE_S


@pytest.mark.slow
@pytest.mark.parametrize("strategy", STRATEGIES)
def test_resumed_from_disk_is_unbroken_plus_overhead(strategy: str, tmp_path: Path) -> None:
    """At seeded random halt times, a run saved and resumed ends at unbroken + halt_overhead_s."""
    for at_s in halt_times(strategy):
        state = tmp_path / f"{at_s}.state"
        halted = run_scenario(with_faults(paper(), [f"stop@{at_s}s"]),
                              RunConfig(strategy=strategy, state_path=state))
        assert halted.outcome == "halted"
        saved = load_state(state)
        resumed = run_scenario(saved.ctx.scenario, RunConfig.resuming(saved))
        assert_same_dig_plus_overhead(resumed, strategy)


def test_resumed_in_process_mid_tool_change_is_unbroken_plus_overhead() -> None:
    """Resumed in-process mid tool change (issue 10's 198 s case), the time is accounted for."""
    operator = Operator()
    operator.resume()  # already pressed: the halted run goes on at once
    resumed = run_scenario(with_faults(paper(), ["stop@198s"]), RunConfig(strategy="volume"),
                           operator=operator)
    assert_same_dig_plus_overhead(resumed, "volume")


def test_an_unbroken_run_has_no_halt_overhead_in_its_json() -> None:
    """`halt_overhead_s` is absent from a run that was never halted (the golden JSON holds)."""
    assert "halt_overhead_s" not in unbroken_run("volume").as_json()["stats"]


def test_keyhole_run_saves_and_resumes_to_the_unbroken_dig(tmp_path: Path) -> None:
    """A `keyhole` run (its own knowledge and planner classes) is saved at a halt and resumed."""
    config = RunConfig(rules="keyhole")
    unbroken = run_scenario(paper(), config)
    state = tmp_path / "keyhole.state"
    halted = run_scenario(with_faults(paper(), ["stop@300s"]),
                          RunConfig(rules="keyhole", state_path=state))
    assert halted.outcome == "halted" and state.is_file()
    saved = load_state(state)
    resumed = run_scenario(saved.ctx.scenario, RunConfig.resuming(saved))
    assert resumed.rulebook == unbroken.rulebook == "keyhole"
    assert [s.rule for s in resumed.steps] == [s.rule for s in unbroken.steps]
    got, want = stats_without_time(resumed), stats_without_time(unbroken)
    got.pop("passed"), want.pop("passed")
    assert got == want


def test_a_second_stop_during_the_resent_command_loses_nothing(tmp_path: Path) -> None:
    """Issue 22's case: stops at 300 s and 500 s (in the re-sent cut), resumed twice from files."""
    first, second = tmp_path / "s2.state", tmp_path / "s2b.state"
    halted = run_scenario(with_faults(paper(), ["stop@300s", "stop@500s"]),
                          RunConfig(state_path=first))
    assert halted.outcome == "halted"
    again = run_scenario(paper(), RunConfig.resuming(load_state(first), second))
    assert again.outcome == "halted" and second.is_file()
    resumed = run_scenario(paper(), RunConfig.resuming(load_state(second)))
    assert_same_dig_plus_overhead(resumed, "volume")


def test_a_stop_after_the_last_evaluation_halts_and_resumes(tmp_path: Path) -> None:
    """A stop once the outcome is chosen, before the Stop leaf, halts (no 200,000-tick spin)."""
    config = RunConfig(strategy="element", rules="keyhole")
    recorder = Recorder()
    unbroken = run_scenario(paper(), config, listeners=[recorder])
    # a stop inside the tick that ends with the last report: the guards see it on the next
    # tick, after the evaluation chose the outcome and before the Stop leaf runs
    last_report_s = recorder.of("report")[-1].t_s
    tick_before_s = max(e.t_s for e in recorder.of("tick") if e.t_s < last_report_s)
    at = f"stop@{round(0.5 * (tick_before_s + last_report_s), 1)}s"
    state = tmp_path / "late.state"
    halted = run_scenario(with_faults(paper(), [at]),
                          RunConfig(strategy="element", rules="keyhole", state_path=state))
    assert halted.outcome == "halted" and halted.stats.ticks <= unbroken.stats.ticks
    assert at in halted.reason and state.is_file()
    resumed = run_scenario(paper(), RunConfig.resuming(load_state(state)))
    assert (resumed.outcome, resumed.reason) == (unbroken.outcome, unbroken.reason)
    got, want = stats_without_time(resumed), stats_without_time(unbroken)
    assert got == want
    overhead = resumed.stats.halt_overhead_s
    assert overhead is not None and overhead > 0.0
    assert resumed.stats.sim_time_s == pytest.approx(unbroken.stats.sim_time_s + overhead,
                                                     abs=TOLERANCE_S)
