"""Any halts, any times: a run stopped 1-3 times and resumed digs as the unbroken one, in its time.

For random stop schedules, in each strategy, under `paper1985` and `keyhole`, resumed either by
the operator in-process or through a chain of state files, the run ends with the unbroken run's
outcome, steps and excavation, and its simulated time is the unbroken run's plus
`halt_overhead_s`, which is never negative.
"""

from __future__ import annotations

from functools import cache
from pathlib import Path
from tempfile import TemporaryDirectory

import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from rex_bt.record.results import RunResult
from rex_bt.run.config import RunConfig
from rex_bt.run.runner import run_scenario
from rex_bt.run.state import load_state
from rex_bt.safety.faults import with_faults
from rex_bt.safety.operator import Operator
from tests.safety_fixtures import paper, stats_without_time

STRATEGIES = ("element", "sequence", "volume")
RULEBOOKS = ("paper1985", "keyhole")
CASES = 14  # per strategy and rulebook: 84 in all, about 40 s; derandomised (the same each time)
TOLERANCE_S = 1e-6  # float sums in another order; a halt's overhead is seconds
MAX_CHAIN = 8  # resumes from files before the test calls the chain endless


@cache
def unbroken_run(strategy: str, rules: str) -> RunResult:
    """The paper's example with no fault."""
    return run_scenario(paper(), RunConfig(strategy=strategy, rules=rules))


def schedules(strategy: str, rules: str) -> st.SearchStrategy[tuple[float, ...]]:
    """1-3 stop times [s] inside the unbroken run, to 0.1 s."""
    end_s = unbroken_run(strategy, rules).stats.sim_time_s
    times = st.floats(1.0, end_s - 1.0).map(lambda t: round(t, 1))
    return st.lists(times, min_size=1, max_size=3).map(lambda ts: tuple(sorted(ts)))


def resumed_in_process(strategy: str, rules: str, stops: tuple[float, ...]) -> RunResult:
    """The run with these stops, the operator pressing Resume after each at once."""
    operator = Operator()
    operator.resume()  # already pressed: every halt carries on at once
    scenario = with_faults(paper(), [f"stop@{t}s" for t in stops])
    return run_scenario(scenario, RunConfig(strategy=strategy, rules=rules), operator=operator)


def resumed_from_files(strategy: str, rules: str, stops: tuple[float, ...],
                       folder: Path) -> RunResult:
    """The run with these stops, each halt saved to a file and resumed from it (a new run)."""
    state = folder / "0.state"
    scenario = with_faults(paper(), [f"stop@{t}s" for t in stops])
    result = run_scenario(scenario, RunConfig(strategy=strategy, rules=rules, state_path=state))
    for n in range(1, MAX_CHAIN):
        if result.outcome != "halted":
            return result
        saved = load_state(state)
        state = folder / f"{n}.state"
        result = run_scenario(saved.ground.scenario, RunConfig.resuming(saved, state))
    raise AssertionError(f"still halted after {MAX_CHAIN} resumes: {result.reason}")


@pytest.mark.slow
@pytest.mark.parametrize("rules", RULEBOOKS)
@pytest.mark.parametrize("strategy", STRATEGIES)
def test_resumed_runs_dig_as_the_unbroken_one_in_its_time_plus_the_overhead(
        strategy: str, rules: str) -> None:
    """Resumed after 1-3 stops: same outcome, steps and dig; time = unbroken + halt_overhead_s."""

    @settings(max_examples=CASES, deadline=None, derandomize=True, database=None,
              suppress_health_check=[HealthCheck.too_slow])
    @given(stops=schedules(strategy, rules), from_files=st.booleans())
    def case(stops: tuple[float, ...], from_files: bool) -> None:
        event(f"{len(stops)} stop(s), {'files' if from_files else 'in-process'}")
        check_resumed(strategy, rules, stops, from_files)

    case()


def check_resumed(strategy: str, rules: str, stops: tuple[float, ...], from_files: bool) -> None:
    """The run with these stops, resumed, against the unbroken one."""
    if from_files:
        with TemporaryDirectory() as folder:
            resumed = resumed_from_files(strategy, rules, stops, Path(folder))
    else:
        resumed = resumed_in_process(strategy, rules, stops)
    unbroken = unbroken_run(strategy, rules)
    assert (resumed.outcome, resumed.reason) == (unbroken.outcome, unbroken.reason)
    assert [s.rule for s in resumed.steps] == [s.rule for s in unbroken.steps]
    got, want = stats_without_time(resumed), stats_without_time(unbroken)
    got.pop("passed"), want.pop("passed")  # re-sent commands are counted again (README)
    assert got == want  # excavated %, primary %, target exposed %, strikes, clips, ...
    # None: every stop came after the last tick's start (a tick may pass its time), no halt
    overhead = resumed.stats.halt_overhead_s or 0.0
    assert overhead >= 0.0
    assert resumed.stats.sim_time_s == pytest.approx(unbroken.stats.sim_time_s + overhead,
                                                     abs=TOLERANCE_S)
