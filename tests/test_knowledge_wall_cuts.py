"""Lines the scans missed that run along the trench: the cross slit before the auger, run on."""

from __future__ import annotations

import re
from dataclasses import replace
from pathlib import Path

import pytest

from rex_bt.interface import Detection, Observation
from rex_bt.knowledge.decisions import SLIT_RULE, Decision
from rex_bt.knowledge.planning import ToolSizes
from rex_bt.knowledge.risk import StrikeRisk
from rex_bt.knowledge.rulebook import load_rulebook, parse_rulebook
from rex_bt.knowledge.site_frame import TargetFrame
from rex_bt.knowledge.wall_cuts import CROSS_REGION, cut_decision, run_on, trench_across
from rex_bt.record.results import RunResult
from rex_bt.run.config import RunConfig
from rex_bt.run.runner import run_scenario
from rex_bt.world.geometry import Cuboid
from rex_bt.world.scenario import DEFAULT_SENSORS, load_scenario, load_scenario_text
from rex_bt.world_model.looks import Look
from rex_bt.world_model.model import WorldModel
from rex_bt.world_model.preplan import from_preplan

WORLDS = Path(__file__).resolve().parent.parent / "worlds"
PARALLEL = WORLDS / "parallel_plastic_wet_clay.yaml"
IN = 0.0254
TOOLS = ToolSizes((12 * IN, 12 * IN, 12 * IN), (4 * IN, 4 * IN, 4 * IN), 6 * IN,
                  sensors_may_miss=True)


def _model() -> WorldModel:
    """The parallel world's preplan, the target confirmed where the map draws it, scanned."""
    model = from_preplan(load_scenario(PARALLEL).spec)
    target = model.objects["target"]
    model.integrate([Detection(target.bounds, 0.02, "magnetometer", True, model.site)])
    model.looks = (Look(model.site, 0.1, ("magnetometer", "radar", "sonar")),)
    return model


def _frame(model: WorldModel) -> TargetFrame:
    assert model.target is not None
    return TargetFrame.of(model.site, model.target.envelope, 6 * IN, 12 * IN)


def _risk(model: WorldModel, may_miss: bool = True) -> StrikeRisk:
    return StrikeRisk(model.site, tuple(DEFAULT_SENSORS.values()), may_miss, 30.0, 0.6)


def _trench(model: WorldModel, frame: TargetFrame) -> Cuboid:
    return frame.box((0.0, 60 * IN), trench_across(model, frame, 1.5 * IN), (-26 * IN, 0.0))


def test_wet_clay_over_the_budget_gets_a_cross_slit_through_the_whole_trench() -> None:
    """Over the budget: the air knife's slit across the trench, its width and depth, 4 in long."""
    model = _model()
    frame = _frame(model)
    trench = _trench(model, frame)
    cut = cut_decision(model, frame, trench, _risk(model), load_rulebook("keyhole"), TOOLS)
    assert cut is not None and cut.domain is not None
    assert (cut.activity, cut.region, cut.rule) == ("secondary", CROSS_REGION, SLIT_RULE)
    assert frame.across_range(cut.domain) == frame.across_range(trench)
    assert (cut.domain.lo[2], cut.domain.hi[2]) == (trench.lo[2], trench.hi[2])
    assert frame.along_range(cut.domain) == pytest.approx((0.0, 4 * IN))
    assert "over the budget of 0.5 %" in cut.reason


def test_no_cross_slit_without_a_budget_or_with_a_scanner_that_sees_all() -> None:
    """No budget (1), no risk model, or ideal sensors in range: the auger digs as planned."""
    model = _model()
    frame = _frame(model)
    trench = _trench(model, frame)
    keyhole = load_rulebook("keyhole")
    text = (Path(__file__).resolve().parents[1] / "rex_bt" / "knowledge" / "keyhole.yaml"
            ).read_text()
    lifted = parse_rulebook(re.sub(r"max_strike_probability: [0-9.]+",
                                   "max_strike_probability: 1", text), "lifted")
    assert cut_decision(model, frame, trench, _risk(model), lifted, TOOLS) is None
    assert cut_decision(model, frame, trench, None, keyhole, TOOLS) is None
    assert cut_decision(model, frame, trench, _risk(model, may_miss=False), keyhole,
                        TOOLS) is None


def test_a_trench_whose_lines_were_dug_through_needs_no_cross_slit() -> None:
    """Its cross-section dug and the slit along its middle: every line is uncovered, no cut."""
    model = _model()
    frame = _frame(model)
    trench = _trench(model, frame)
    risk = _risk(model)
    z = (trench.lo[2], trench.hi[2])
    risk.charged.append(frame.box((0.0, 4 * IN), frame.across_range(trench), z))
    slit = Decision("secondary", "slit", SLIT_RULE, "the slit",
                    frame.box((0.0, 60 * IN), (28 * IN, 32 * IN), z), "down")
    keyhole = load_rulebook("keyhole")
    assert cut_decision(model, frame, trench, risk, keyhole, TOOLS) is not None  # no slit yet
    assert cut_decision(model, frame, trench, risk, keyhole, TOOLS, slit) is None


def _seen(axis: int | None) -> Observation:
    return Observation((4 * IN, 4 * IN), "plastic", axis, (), 0.0, 0.0)


def test_an_uncovered_line_runs_on_through_the_site_a_block_and_the_target_do_not() -> None:
    """A stub seen to run along x grows to both site faces; a stone and the target keep theirs."""
    model = _model()
    stub = Cuboid((0.0, 36 * IN, -24 * IN), (12 * IN, 40 * IN, -20 * IN))
    stone = Cuboid((20 * IN, 10 * IN, -10 * IN), (24 * IN, 14 * IN, -6 * IN))
    model.integrate([Detection(stub, 0.01, "exposure", observed=_seen(0)),
                     Detection(stone, 0.01, "exposure", observed=_seen(None))], exposed=True)
    target = model.objects["target"]
    model.objects["target"] = replace(target, status="exposed", seen=_seen(0),
                                      bounds=target.bounds.with_face(0, 1, 30 * IN))
    name = {o.bounds: n for n, o in model.objects.items()}
    assert run_on(model) == [name[stub]]
    line = model.objects[name[stub]].bounds
    assert (line.lo[0], line.hi[0]) == (0.0, 60 * IN) and (line.lo[1], line.hi[2]) == (
        stub.lo[1], stub.hi[2])
    assert model.objects[name[stone]].bounds == stone
    assert model.objects["target"].bounds.hi[0] == pytest.approx(30 * IN)
    assert run_on(model) == []  # a line that runs the site already is left


def _run(seed: int) -> RunResult:
    return run_scenario(load_scenario(PARALLEL), RunConfig(rules=load_rulebook("keyhole"),
                                                           seed=seed, strategy="volume"))


@pytest.mark.parametrize("seed", [2, 9])
def test_the_parallel_plastic_line_is_uncovered_by_the_cross_slit_not_struck(seed: int) -> None:
    """Seeds that struck it (2: its stub was not run on; 9: past the cut): exposed, 0 struck."""
    result = _run(seed)
    assert result.stats.strikes == 0 and result.outcome == "exposed"
    assert any(s.region == CROSS_REGION and s.rule == SLIT_RULE for s in result.steps)


def test_the_shipped_budget_does_not_accept_a_line_that_is_always_there() -> None:
    """Moist clay (12 dB/m), seed 3: the trench, slit dug, predicts 0.9 %; keyhole cuts across.

    A 1 % budget took that trench with the auger as it was, the plastic line beside the target
    unseen in it; the shipped budget sits below the trench's risk, so the air knife cuts first.
    """
    text = PARALLEL.read_text().replace("radar_attenuation_db_per_m: 30",
                                        "radar_attenuation_db_per_m: 12")
    result = run_scenario(load_scenario_text(text, "moist.yaml"),
                          RunConfig(rules=load_rulebook("keyhole"), seed=3, strategy="volume"))
    cut = [s for s in result.steps if s.region == CROSS_REGION]
    assert cut and "predicted strike risk to 0.9 %" in cut[0].reason
    assert result.stats.strikes == 0 and result.outcome == "exposed"
