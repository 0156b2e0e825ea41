"""A run's result from its context at the end, and from the truth where the ground tells it."""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

from rex_bt.behaviours.context import RunContext
from rex_bt.interface import DESTRUCTIVE_TOOLS, MonitoredGround
from rex_bt.knowledge.risk import StrikeRisk
from rex_bt.oracle import TruthOracle, oracle_of
from rex_bt.record.pauses import pauses_of
from rex_bt.record.results import TRULY_EXPOSED_PCT, RunResult, RunStats
from rex_bt.world.geometry import Cuboid
from rex_bt.world.scenario_types import Scenario
from rex_bt.world_model.identity import describe_view, match
from rex_bt.world_model.model import WorldModel


def run_result(
    scenario: Scenario, strategy: str, seed: int, ctx: RunContext, ground: MonitoredGround,
    ticks: int,
) -> RunResult:
    """The run's result: its steps, outcome and statistics, the truth's where the ground has one.

    Args:
        scenario: the world run.
        strategy: the control strategy's name.
        seed: the sensor-noise seed.
        ctx: the run's context at its end.
        ground: the run's ground (its `TruthOracle`, if any, gives the truth statistics).
        ticks: the ticks run.

    Returns:
        The `RunResult`.
    """
    truth = oracle_of(ground)
    stats = _stats(ctx, ticks, truth)
    strike = ctx.strike
    first = truth.metrics().first_strike if truth is not None else None
    if strike is not None and first is not None:
        strike = replace(strike, true_object=first.name)
    return RunResult(
        world=scenario.source,
        strategy=strategy,
        rulebook=ctx.knowledge.rules.name,
        seed=seed,
        outcome=ctx.outcome or "halted",
        reason=ctx.reason,
        steps=tuple(ctx.steps),
        stats=stats,
        exposure_evidence=exposure_evidence(ctx.model),
        strike=strike,
        strike_risk=strike_risk(ctx.risk),
        pauses=pauses_of(ctx.bus.events),
    )


def _stats(ctx: RunContext, ticks: int, truth: TruthOracle | None) -> RunStats:
    """The statistics: the supervisor's own counts, and the truth's where the ground has one."""
    known = RunStats(
        clips=ctx.tally.clips,
        passed=ctx.link.passed,
        extensions=ctx.tally.extensions,
        excavated_pct=0.0,
        primary_pct=0.0,
        strikes=0,
        min_clearance_m=None,
        target_exposed_pct=None,
        sim_time_s=ctx.clock_s,
        tool_changes=ctx.machine.tool_changes,
        ticks=ticks,
        model_disagreement_m=None,
        halt_overhead_s=ctx.halt_overhead_s,
        true_exposed=None,
        benches=ctx.benches,
        predicted_strike_risk=ctx.risk.probability if ctx.risk is not None else 0.0,
    )
    if truth is None:  # what the supervisor's reports say it removed and struck
        removed = ctx.removed_m3_by_tool
        total = sum(removed.values())
        destructive = sum(v for tool, v in removed.items() if tool in DESTRUCTIVE_TOOLS)
        return replace(known, excavated_pct=100.0 * total / ctx.scenario.site.bounds.volume,
                       primary_pct=100.0 * destructive / total if total > 0 else 0.0,
                       strikes=int(ctx.strike is not None))
    metrics = truth.metrics()
    clearance = metrics.min_primary_clearance_m
    return replace(
        known,
        excavated_pct=metrics.excavated_pct,
        primary_pct=metrics.primary_pct,
        strikes=metrics.strikes,
        min_clearance_m=clearance if math.isfinite(clearance) else None,
        target_exposed_pct=metrics.target_exposed_pct,
        model_disagreement_m=model_disagreement(ctx.model, truth.true_object_bounds()),
        floor_pct=metrics.floor.pct if metrics.floor is not None else None,
        time_floor_s=metrics.floor.time_s if metrics.floor is not None else None,
        tool_floor_pct=metrics.floor.tool_pct if metrics.floor is not None else None,
        strikes_undetected=metrics.strikes_by_cause.get("undetected", 0),
        strikes_misplaced=metrics.strikes_by_cause.get("misplaced", 0),
        strikes_planner=metrics.strikes_by_cause.get("planner", 0),
        true_exposed=metrics.target_exposed_pct >= TRULY_EXPOSED_PCT,
        removed_pct_by_tool=_shares(dict(metrics.removed_m3_by_tool)) if ctx.scenario.tools.more
        else None,
    )


def _shares(removed_m3: dict[str, float]) -> dict[str, float]:
    """Each tool's share of the soil removed [%] (all 0 when nothing was removed)."""
    total = sum(removed_m3.values())
    return {t: 100.0 * v / total if total > 0 else 0.0 for t, v in removed_m3.items()}


def strike_risk(risk: StrikeRisk | None) -> dict[str, Any] | None:
    """The strike risk believed: its rate, its chance and the largest contributors (issue 29).

    Args:
        risk: the run's strike-risk ledger (None: not kept).

    Returns:
        The JSON's `strike_risk` object, or None.
    """
    if risk is None:
        return None
    return {"rate": round(risk.rate, 6), "probability": round(risk.probability, 6),
            "lines_per_m2": risk.lines_per_m2,
            "largest": [{"command": c.command, "rate": round(c.rate, 6)} for c in risk.largest()]}


def exposure_evidence(model: WorldModel) -> dict[str, Any] | None:
    """What the close views showed of the believed target and what they ruled out (issue 28).

    Args:
        model: the run's world model at its end.

    Returns:
        The JSON's `exposure_evidence` object, or None without a record.
    """
    record = model.record
    if record is None:
        return None
    target = model.objects.get(model.target_name)
    seen = target.seen if target is not None else None
    doc: dict[str, Any] = {"target": record.name, "record": record.describe(), "seen": None,
                           "matches": False, "confidence": 0.0}
    if seen is not None:
        verdict = match(record, seen)
        doc.update(seen=describe_view(seen), matches=verdict.confidence >= model.min_confidence,
                   confidence=round(verdict.confidence, 4),
                   bare_m=[[round(a, 4), round(b, 4)] for a, b in seen.bare_m])
    doc["ruled_out"] = [{"name": r.name, "seen": describe_view(r.seen), "why": r.why,
                         "confidence": round(r.confidence, 4)} for r in model.rejected]
    return doc


def model_disagreement(model: WorldModel, truth: dict[str, Cuboid]) -> float | None:
    """Largest face error [m], inside the site, between an exposed believed object and the truth.

    The true target is set against the target as the supervisor believes it (not against
    whatever exposed object lies nearest it: the wrong pipe uncovered then reads as its error).

    Args:
        model: the run's world model at its end.
        truth: object name -> true box (the oracle's).

    Returns:
        The largest error [m], or None when nothing exposed can be compared.
    """
    worst: float | None = None
    for name, true_bounds in truth.items():
        inside = true_bounds.intersection(model.site)
        if inside is None:
            continue
        best = None
        target = model.objects.get(model.target_name)
        if name == model.target_name and target is not None and (
                target.status == "exposed" or model.target_identified):
            best = (0.0, target)  # the target as believed, wherever it is (issue 22 #10)
        for obj in model.objects.values() if best is None else ():
            if obj.status != "exposed":
                continue
            common = obj.bounds.intersection(inside.inflated(obj.uncertainty_m + 0.05))
            if common is not None and (best is None or common.volume > best[0]):
                best = (common.volume, obj)
        if best is None:
            continue
        believed = best[1].bounds.intersection(model.site) or best[1].bounds
        err = max(
            max(abs(a - b) for a, b in zip(believed.lo, inside.lo, strict=True)),
            max(abs(a - b) for a, b in zip(believed.hi, inside.hi, strict=True)),
        )
        worst = err if worst is None else max(worst, err)
    return worst
