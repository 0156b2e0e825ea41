"""Fallback knowledge: each alternative in turn, with its rule and reason; why a run gives up."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from py_trees.blackboard import Blackboard
from tree_fixtures import WORLDS, tick_statuses

from rex_bt.knowledge.decisions import Decision
from rex_bt.knowledge.fallbacks import (
    SCAN_CLOSE_STANDOFF_M,
    Attempt,
    FallbackView,
    give_up_reason,
    lean_axis,
    primary_heading,
    primary_lean,
    primary_to_secondary,
    scan_closer,
    secondary_heading,
    secondary_lance,
    secondary_trench,
)
from rex_bt.record.events import EventBus
from rex_bt.run.build import build_context
from rex_bt.run.config import RunConfig
from rex_bt.run.runner import run_scenario
from rex_bt.run.saved import SavedRun
from rex_bt.run.state import STATE_VERSION, load_state, save_state
from rex_bt.world.geometry import Cuboid
from rex_bt.world.scenario import load_scenario, load_scenario_text
from rex_bt.world_model.preplan import from_preplan
from robot.model import RexArm, TruckPlacement
from robot.reach import parking_advice

CORNER = Decision("primary", "origin corner", "prim_ex_plan::corner", "dig", Cuboid(
    (0.05, 0.1, -1.4), (1.45, 0.6, -0.5)), "down")
SELP = Decision("secondary", "origin corner / SELP box 1", "sec_ex_plan::selp", "advance",
                Cuboid((0.05, 0.6, -1.4), (1.45, 1.2, -0.5)), "+y", "origin corner")


def _view(identified: bool = True) -> FallbackView:
    scenario = load_scenario(WORLDS / "paper_example.yaml")
    ctx, _ = build_context(scenario, RunConfig(), EventBus())
    model = from_preplan(scenario.spec)
    model.target_identified = identified
    return FallbackView(model, ctx.knowledge.planner, 0.1, (-0.9, 2.5))


def _failed(decision: Decision, why: str = "primary cannot work it (unreachable)") -> Attempt:
    return Attempt(decision.activity, decision.rule, why, decision, (decision.domain,))


def test_the_auger_leans_fifteen_then_thirty_degrees_away_from_the_truck() -> None:
    """A plumb plan that failed leans 15 deg, then 30 deg, then the lean has nothing more."""
    view = _view()
    first = primary_lean([_failed(CORNER)], view)
    assert first is not None and first.rule == "fallback::primary_lean"
    assert math.degrees(first.lean_rad) == pytest.approx(15.0)
    assert first.domain == CORNER.domain and first.region == "origin corner"
    second = primary_lean([_failed(CORNER), _failed(first)], view)
    assert second is not None and math.degrees(second.lean_rad) == pytest.approx(30.0)
    assert primary_lean([_failed(CORNER), _failed(first), _failed(second)], view) is None


def test_a_lean_tilts_the_axis_away_from_the_truck_and_keeps_it_downward() -> None:
    """Truck at -x of the point: the leaning axis points +x and down, at the decision's angle."""
    lean = primary_lean([_failed(CORNER)], _view())
    assert lean is not None
    axis = lean_axis(lean, (1.0, 2.5), (-0.9, 2.5))
    assert axis is not None
    assert axis[0] > 0 and axis[1] == pytest.approx(0.0) and axis[2] < 0
    assert math.degrees(math.acos(-axis[2])) == pytest.approx(15.0)
    assert lean_axis(CORNER, (1.0, 2.5), (-0.9, 2.5)) is None


def test_another_heading_points_away_from_the_truck_each_once() -> None:
    """The corner lies -y (farther) and +x of the truck: -y first, then +x, then none."""
    view = _view()
    first = primary_heading([_failed(CORNER)], view)
    assert first is not None and (first.heading, first.rule) == ("-y", "fallback::primary_heading")
    second = primary_heading([_failed(CORNER), _failed(first)], view)
    assert second is not None and second.heading == "+x"
    assert primary_heading([_failed(CORNER), _failed(first), _failed(second)], view) is None


def test_the_region_the_auger_could_not_work_goes_to_the_air_knife_once() -> None:
    """The hand-over keeps the region and its volume, for the air knife, and is offered once."""
    view = _view()
    handed = primary_to_secondary([_failed(CORNER)], view)
    assert handed is not None
    assert (handed.activity, handed.region, handed.rule) == (
        "secondary", "origin corner", "fallback::primary_to_secondary")
    assert handed.domain == CORNER.domain and "air knife" in handed.reason
    assert primary_to_secondary([_failed(CORNER), _failed(handed)], view) is None


def test_only_what_failed_is_worked_again() -> None:
    """An element-control plan that failed halfway hands on the hull of what it left undone."""
    rest = (Cuboid((0.75, 0.1, -1.4), (1.45, 0.6, -0.9)), Cuboid((0.75, 0.1, -0.9), (1.45, 0.6,
                                                                                        -0.5)))
    handed = primary_to_secondary([Attempt("primary", CORNER.rule, "no", CORNER, rest)], _view())
    assert handed is not None and handed.domain == Cuboid((0.75, 0.1, -1.4), (1.45, 0.6, -0.5))


def test_the_air_knife_tries_from_above_then_the_plunged_lance() -> None:
    """A face it could not advance: from above first, then the plunged lance, then nothing."""
    view = _view()
    above = secondary_heading([_failed(SELP)], view)
    assert above is not None and above.heading == "down"
    assert above.working_domain == "origin corner"
    lance = secondary_lance([_failed(SELP), _failed(above)], view)
    assert lance is not None and lance.rule == "fallback::secondary_lance"
    assert lance.heading == "down" and "plunge" in lance.reason
    assert secondary_lance([_failed(SELP), _failed(above), _failed(lance)], view) is None


def test_a_length_no_domain_reached_is_trenched_from_above() -> None:
    """An evaluation that gave up on the target's length gets one trench over that length."""
    view = _view()
    verdict = Attempt("secondary", "stop::unreachable", "no rule can clear the target")
    trench = secondary_trench([verdict], view)
    assert trench is not None and trench.rule == "fallback::secondary_trench"
    assert "no rule can clear the target" in trench.reason and "air knife" in trench.reason
    assert trench.domain is not None and trench.heading == "down"
    target = view.model.objects["gas_main"].envelope
    assert trench.domain.lo[0] <= max(target.lo[0], 0.0) + 1e-9
    assert trench.domain.lo[2] < target.lo[2] and trench.domain.hi[2] == view.model.site.hi[2]
    offered = FallbackView(view.model, view.planner, view.standoff_m, view.truck_xy_m, (trench,))
    assert secondary_trench([verdict], offered) is None  # never the same trench twice


def test_a_scan_that_found_nothing_looks_again_from_closer_once_per_floor() -> None:
    """Not found: one closer scan from the floor, with the stand-off it will use; then nothing."""
    view = _view(identified=False)
    verdict = Attempt("scan", "scan_eval::not_found", "target not found", outcome="not_found")
    closer = scan_closer([verdict], view)
    assert closer is not None and closer.rule == "fallback::scan_closer"
    assert closer.domain is not None and closer.domain.hi[2] == view.model.site.hi[2]
    assert f"{SCAN_CLOSE_STANDOFF_M / 0.0254:.0f} in over the soil" in closer.reason
    again = FallbackView(view.model, view.planner, view.standoff_m, view.truck_xy_m, (closer,))
    assert scan_closer([verdict], again) is None
    assert primary_lean([verdict], view) is None  # alternatives of other activities do not apply


def test_the_reason_to_give_up_names_the_failure_then_each_alternative() -> None:
    """The run's reason: the first failure, then each alternative's rule and what it met."""
    lean = primary_lean([_failed(CORNER)], _view())
    assert lean is not None
    chain = [_failed(CORNER, "primary cannot work the origin corner (unreachable)"),
             _failed(lean, "primary cannot work the origin corner (clearance)")]
    assert give_up_reason(chain, "x") == (
        "primary cannot work the origin corner (unreachable); alternatives tried: "
        "primary_lean: primary cannot work the origin corner (clearance)")
    assert give_up_reason([], "nothing failed") == "nothing failed"


def test_parking_where_the_advice_says_brings_the_point_within_reach() -> None:
    """Out of reach from 9 m; parked where the advice says, the same point is reached."""
    point = (1.5, 1.0, 0.1)
    far = RexArm.load(TruckPlacement(-9.0, 2.5, 0.0))
    advice = parking_advice(far, "scanner", point)
    assert advice is not None and advice.side == "-x" and advice.beyond_m > 5.0
    assert "park the truck within" in advice.sentence("target")
    dx, dy = point[0] - (-9.0), point[1] - 2.5
    scale = (advice.radius_m - 0.1) / math.hypot(dx, dy)
    near = RexArm.load(TruckPlacement(point[0] - dx * scale, point[1] - dy * scale, 0.0))
    assert parking_advice(near, "scanner", point) is None


def test_a_scan_that_finds_nothing_finds_the_target_from_closer() -> None:
    """A pipe 2.55 m below the array at the top slice's floor, 2.47 m with it closer: found."""
    text = (WORLDS / "too_deep.yaml").read_text().replace("[0, 2.5, 14], to: [5, 2.5, 14]",
                                                           "[0, 2.5, 11.2], to: [5, 2.5, 11.2]")
    run = tick_statuses(text, ("Scan from closer",), until_steps=8)
    rules = [s.rule for s in run.ctx.steps]
    assert rules[2:7] == ["scan_plan::site", "scan_plan::site", "prim_ex_plan::top_slice",
                          "scan_plan::site", "fallback::scan_closer"]
    assert run.ctx.model.target is not None  # found from closer: the excavation goes on
    assert run.ctx.outcome is None and not rules[7].startswith("stop::")
    assert [status for _, (status,) in run.changes] == ["INVALID", "RUNNING", "SUCCESS",
                                                         "INVALID"]


@pytest.mark.slow
def test_a_corner_the_auger_cannot_work_goes_to_the_air_knife_and_the_run_exposes() -> None:
    """Truck 3.4 m off: the far corner fails plumb, leaning and level; the air knife digs it."""
    text = (WORLDS / "paper_example.yaml").read_text().replace(
        "truck: {x: -0.9 m, y: 2.5, yaw: 0 deg}", "truck: {x: -3.4 m, y: 2.5, yaw: 0 deg}")
    result = run_scenario(load_scenario_text(text, "far_truck.yaml"), RunConfig(guards=False))
    assert result.outcome == "exposed" and result.stats.strikes == 0
    tried = [(s.activity, s.region, s.rule) for s in result.steps if "fallback" in s.rule]
    assert tried == [
        ("primary", "far corner along x", "fallback::primary_lean"),
        ("primary", "far corner along x", "fallback::primary_lean"),
        ("primary", "far corner along x", "fallback::primary_heading"),
        ("primary", "far corner along x", "fallback::primary_heading"),
        ("secondary", "far corner along x", "fallback::primary_to_secondary"),
    ]
    rules = [s.rule for s in result.steps]
    assert rules[rules.index("fallback::primary_to_secondary") + 1] == "prim_ex_plan::middle"
    assert result.stats.primary_pct < 72.6  # the paper run's share: the air knife did more
    assert result.stats.target_exposed_pct == 100.0


def test_a_saved_run_keeps_its_failure_attempts_and_alternatives(tmp_path: Path) -> None:
    """The blackboard keys the fallbacks hand each other survive a state file's round trip."""
    ctx, ground = build_context(load_scenario(WORLDS / "paper_example.yaml"), RunConfig(),
                                EventBus())
    attempt = _failed(CORNER)
    ctx.failure = attempt.failure
    Blackboard.set(f"{ctx.blackboard_ns}/attempts", (attempt,))
    Blackboard.set(f"{ctx.blackboard_ns}/alternatives", (CORNER,))
    save_state(tmp_path / "run.state", SavedRun(STATE_VERSION, ctx, ground, 7, "volume", 0))
    for key in ("failure", "attempts", "alternatives"):  # a fresh process has none of them
        Blackboard.unset(f"{ctx.blackboard_ns}/{key}")
    back = load_state(tmp_path / "run.state").ctx
    assert back.failure == attempt.failure and back.attempts == (attempt,)
    assert Blackboard.get(f"{back.blackboard_ns}/alternatives") == (CORNER,)


def test_an_alternative_that_takes_the_rest_of_a_slice_keeps_what_the_auger_dug(
        monkeypatch: pytest.MonkeyPatch) -> None:
    """A site where the auger digs most of the top slice, then hands the rest to the air knife.

    The air knife's domain is only the rest; the auger's half stays free space, so the scan of
    the slice floor plans over it and the run exposes the target (it ended unreachable when the
    half was forgotten: the scanner head met "soil" where the auger had dug). The auger's
    clearance is the whole zone here, as before issue 24: the cut that ends on the zone's face
    then fails part-way, which is the failure this test needs.
    """
    from rex_bt.record.event_kinds import WorldModelEvent

    monkeypatch.setattr("rex_bt.behaviours.activities.work.ZONE_FACE_SLACK_M", 0.0)
    from rex_bt.world.scenario import load_scenario_text
    from rex_bt.world.worldgen import generate_world_text

    scenario = load_scenario_text(generate_world_text(9124, obstructions=3), "world_09124.yaml")
    kept: list[WorldModelEvent] = []
    result = run_scenario(
        scenario, RunConfig(strategy="element", rules="modern_18in", seed=9100),
        listeners=[lambda e: kept.append(e.payload) if isinstance(e.payload, WorldModelEvent)
                   and e.payload.change == "worked_kept" else None])
    assert any(s.rule == "fallback::primary_to_secondary" for s in result.steps)
    assert kept and all(e.name == "top slice" and e.domain is not None for e in kept)
    assert result.outcome == "exposed", result.reason
