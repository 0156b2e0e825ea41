"""Halts resumed: a stopped scan is swept again at the unbroken cost; the resume options."""

from __future__ import annotations

import argparse
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from rex_bt.commands.safety_options import (
    add_safety_arguments,
    apply_safety_arguments,
    check_resume_agrees,
)
from rex_bt.errors import RexError
from rex_bt.knowledge.rulebook import load_rulebook
from rex_bt.record.events import EventBus
from rex_bt.record.results import RunResult
from rex_bt.run.build import build_context
from rex_bt.run.config import RunConfig
from rex_bt.run.halting import return_to_work
from rex_bt.safety.operator import Operator
from rex_bt.world.scenario import load_scenario
from tests.safety_fixtures import WORLD, Recorder, paper, run_with, stats_without_time, unbroken

TOLERANCE_S = 1e-6  # float sums in another order; a halt's overhead is seconds


def _stopped_mid_scan() -> tuple[RunResult, Recorder]:
    """The paper's example stopped at 100 s, inside its first scan (90 s to 136 s), resumed."""
    operator = Operator()
    operator.resume()  # Resume is already pressed: the stop's halt carries on at once
    return run_with(["stop@100s"], operator=operator)


def test_a_scan_stopped_and_resumed_is_swept_again_at_the_unbroken_cost() -> None:
    """The halted scan is re-sent; the run digs as unbroken, in its time plus halt_overhead_s.

    Every motion (the stow, the move back, the work) names the tool the arm carries. Not cached:
    a cached run would hide a changed module from a later run in the same process (mutmut).
    """
    result, rec = _stopped_mid_scan()
    assert rec.of("resume") and rec.of("command", resent=True, tool="scanner")
    expected, got = stats_without_time(unbroken()), stats_without_time(result)
    assert got.pop("passed") == expected.pop("passed") + 3  # halt, report, re-send
    assert got == expected and result.outcome == unbroken().outcome
    assert result.stats.halt_overhead_s is not None and result.stats.halt_overhead_s > 1.0
    assert result.stats.sim_time_s == pytest.approx(
        unbroken().stats.sim_time_s + result.stats.halt_overhead_s, abs=TOLERANCE_S)
    tools = {e.data["tool"] for e in rec.of("motion")}
    assert tools <= {"primary", "secondary", "scanner"} and "scanner" in tools


def test_return_to_work_moves_the_arm_back_and_counts_the_move() -> None:
    """With no command to re-send, resuming moves the arm back to where the halt found it."""
    ctx, _ = build_context(paper(), RunConfig(), EventBus())
    q_work = ctx.machine.arm.q_stow + np.array([0.2, 0.1, -0.1, 0.2, 0.1, 0.0, 0.0])
    ctx.halt_q = tuple(float(v) for v in q_work)
    clock = ctx.clock_s
    return_to_work(ctx)
    np.testing.assert_array_equal(ctx.machine.q, q_work)
    assert ctx.halt_q is None and ctx.halt_overhead_s is not None and ctx.halt_overhead_s > 0.0
    assert ctx.clock_s == pytest.approx(clock + ctx.halt_overhead_s)


def _args(*argv: str) -> argparse.Namespace:
    parser = argparse.ArgumentParser()
    add_safety_arguments(parser)
    # the options `rex run` adds beside these, unset (what apply_safety_arguments reads)
    return parser.parse_args(argv, argparse.Namespace(strategy=None, rules=None, seed=None))


def test_the_options_parse_repeated_faults_a_state_file_and_a_resume() -> None:
    """`--fault` repeats; `--state` and `--resume` take a file; the help names what each takes."""
    args = _args("--fault", "stop@300s", "--fault", "gas@600s", "--state", "s.json")
    assert (args.fault, args.state, args.resume) == (["stop@300s", "gas@600s"], "s.json", None)
    parser = argparse.ArgumentParser()
    add_safety_arguments(parser)
    text = parser.format_help()
    assert "--fault FAULT" in text and "--state FILE" in text and "--resume STATE" in text


def test_without_resume_the_faults_join_the_world_and_the_state_path_is_passed() -> None:
    """The world comes back with the injected faults; `--state` becomes the runner's state_path."""
    scenario, config = apply_safety_arguments(_args("--fault", "stop@300s"), paper())
    assert [f.kind for f in scenario.faults][-1] == "stop" and config == RunConfig()
    _, config = apply_safety_arguments(_args("--state", "s.json"), paper())
    assert config == RunConfig(state_path="s.json")
    with pytest.raises(RexError, match="a world file is needed"):
        apply_safety_arguments(_args(), None)


def _saved(strategy: str = "volume", seed: int = 0) -> SimpleNamespace:
    """What check_resume_agrees reads of a saved run: its world, strategy, seed and rulebook."""
    ctx = SimpleNamespace(scenario=paper().spec, knowledge=SimpleNamespace(rules=load_rulebook()))
    return SimpleNamespace(ctx=ctx, strategy=strategy, seed=seed)


def _resume_args(**given: object) -> SimpleNamespace:
    return SimpleNamespace(resume="run.state", **given)


def test_a_resume_agrees_with_the_same_world_strategy_seed_and_rules(tmp_path: Path) -> None:
    """The saved run's own world (another file, faults injected), strategy, seed, rules pass."""
    copy = tmp_path / "the_same_world.yaml"
    copy.write_text(WORLD.read_text())
    same_world = load_scenario(copy)
    assert same_world.source != paper().source
    injected = apply_safety_arguments(_args("--fault", "gas@10s"), same_world)[0]
    check_resume_agrees(_resume_args(strategy="volume", seed=0, rules="paper1985"), _saved(),
                        injected)
    check_resume_agrees(_resume_args(), _saved(), None)  # nothing given: nothing to disagree


@pytest.mark.parametrize(("given", "message"), [
    ({"strategy": "element"}, "--strategy volume, not element"),
    ({"seed": 3}, "--seed 0, not 3"),
    ({"rules": "modern_18in"}, "the rulebook 'paper1985', not modern_18in"),
])
def test_a_resume_refuses_another_strategy_seed_or_rulebook(given: dict[str, object],
                                                            message: str) -> None:
    """Each disagreeing option is refused in one line naming the saved run's value."""
    with pytest.raises(RexError, match=message):
        check_resume_agrees(_resume_args(**given), _saved(), None)


def test_a_resume_refuses_another_world() -> None:
    """A WORLD other than the saved run's is refused, naming both."""
    other = load_scenario(WORLD.parent / "target_along_y.yaml")
    with pytest.raises(RexError, match="leave WORLD out"):
        check_resume_agrees(_resume_args(), _saved(), other)


def test_resume_carries_on_the_saved_run_and_refuses_what_would_change_it(tmp_path: Path) -> None:
    """`--resume` gives the saved world, strategy and seed; a new fault or world is refused."""
    state = tmp_path / "run.state"
    halted, _ = run_with(["stop@100s"], RunConfig(strategy="element", seed=4, state_path=state))
    assert halted.outcome == "halted" and state.exists()
    scenario, config = apply_safety_arguments(_args("--resume", str(state)), None)
    assert scenario.name == paper().name and [f.kind for f in scenario.faults] == ["stop"]
    assert (config.strategy, config.seed) == ("element", 4) and config.resume is not None
    with pytest.raises(RexError, match="--fault cannot change a resumed run"):
        apply_safety_arguments(_args("--resume", str(state), "--fault", "gas@9s"), None)
    other = load_scenario(WORLD.parent / "target_along_y.yaml")
    with pytest.raises(RexError, match="leave WORLD out"):
        apply_safety_arguments(_args("--resume", str(state)), other)
