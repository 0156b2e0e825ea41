"""The tick loop: build the run from a scenario, tick the tree to the end, collect the result."""

from __future__ import annotations

import contextlib
import math
import traceback
from collections.abc import Callable, Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

import py_trees
from py_trees.common import Status

from rex_bt.behaviours.context import RunContext
from rex_bt.errors import project_errors, strict_mode
from rex_bt.interface import CountingLink
from rex_bt.knowledge.choose import make_knowledge
from rex_bt.knowledge.identity import describe_view, match
from rex_bt.knowledge.planning import ToolSizes
from rex_bt.knowledge.risk import StrikeRisk
from rex_bt.knowledge.rulebook import Rulebook, load_rulebook
from rex_bt.machine import Machine
from rex_bt.run.config import RunConfig
from rex_bt.run.event_kinds import (
    ExceptionEvent,
    HaltEvent,
    OutcomeEvent,
    TickEvent,
    TreeEvent,
    TreeShapeEvent,
    TreeStatusEvent,
)
from rex_bt.run.events import EventBus, Listener
from rex_bt.run.results import TRULY_EXPOSED_PCT, RunResult, RunStats
from rex_bt.run.state import STATE_VERSION, SavedRun, resume_context, save_state
from rex_bt.run.tally import Tally
from rex_bt.run.trees import create_rex_tree
from rex_bt.safety.faults import FaultSchedule
from rex_bt.safety.guards import create_guards
from rex_bt.safety.halting import guard_halted, halt_reason, handle_halt, safe_state
from rex_bt.safety.monitor import SafetyMonitor
from rex_bt.safety.operator import Operator
from rex_bt.safety.sensed_site import SensedSite
from rex_bt.sim.site import SimulatedSite
from rex_bt.strategies import make_strategy
from rex_bt.viz.tree_data import preorder_nodes, snapshot_of, tree_shape
from rex_bt.world.geometry import Cuboid
from rex_bt.world.scenario import load_scenario
from rex_bt.world.scenario_types import Scenario
from rex_bt.world_model import WorldModel

_HERE = Path(__file__).resolve().parent.parent  # the rex_bt package
# the repository's worlds/ (a checkout or an editable install), else the copy a wheel carries
DEFAULT_CONFIG = RunConfig()
PAPER_EXAMPLE = next(
    (p for p in (_HERE.parent / "worlds" / "paper_example.yaml",
                 _HERE / "worlds" / "paper_example.yaml") if p.is_file()),
    _HERE.parent / "worlds" / "paper_example.yaml",
)
def build_context(
    scenario: Scenario, config: RunConfig, bus: EventBus
) -> tuple[RunContext, SimulatedSite]:
    """Everything a run needs; the ground is returned apart, for the report's truth metrics."""
    # a campaign's worker is handed the parsed rulebook (its file need not exist there)
    rules = config.rules
    rulebook = rules if isinstance(rules, Rulebook) else load_rulebook(rules)
    ground = SimulatedSite(scenario, config.seed)
    spec = scenario.spec  # all the supervisor may know; the truth stays with the ground
    schedule = FaultSchedule.of(scenario)  # `stop` and `person`; the ground honours the rest
    tally = Tally()
    t = spec.tools
    sizes = ToolSizes(
        (t.primary.reach_x_m, t.primary.reach_y_m, t.primary.reach_z_m),
        (t.secondary.reach_x_m, t.secondary.reach_y_m, t.secondary.reach_z_m),
        t.primary.tolerance_m,
        (t.scanner.head_x_m, t.scanner.head_y_m),
        t.scanner.standoff_m,
        min(s.accuracy_m for s in t.scanner.sensors),
        spec.sensors_may_miss,
    )
    ctx = RunContext(
        scenario=spec,
        knowledge=make_knowledge(rulebook, sizes, tally),
        strategy=make_strategy(config.strategy),
        machine=Machine(spec, blend_waypoints=rulebook.blend_waypoints),
        link=CountingLink(SensedSite(ground, schedule)),
        safety=SafetyMonitor(schedule),
        bus=bus,
        tally=tally,
        model=WorldModel(spec.site.bounds, spec.target_name),
        max_tick_s=config.max_tick_s,
        risk=StrikeRisk(spec.site.bounds, spec.tools.scanner.sensors, spec.sensors_may_miss,
                        spec.surveyed_attenuation_db_per_m, rulebook.risk_lines_per_m2),
    )
    return ctx, ground


def run_scenario(
    scenario: Scenario,
    config: RunConfig = DEFAULT_CONFIG,
    *,
    listeners: Sequence[Listener] = (),
    trace: Callable[[str], None] | None = None,
    operator: Operator | None = None,
    on_tick: Callable[[RunContext], None] | None = None,
) -> RunResult:
    """Run one excavation headless, to its outcome (or carry a saved, halted one on).

    A RexError or robot error raised in a leaf halts the run; any other exception is a bug:
    with `config.strict` it propagates, otherwise the run ends `halted` and its traceback goes
    into the log (an `exception` event). A listener that raises is detached and the run goes on.

    Args:
        scenario: the validated world (`load_scenario`); on resume, the saved run's.
        config: strategy, rulebook, seed, limits, guards, state saving, resume, strictness.
        listeners: called with every event (`Listener`); `AttachingListener`s also get
            read-only views of the scenario, the ground and the arm before the first tick.
        trace: called with the tree, drawn with its statuses, whenever the running leaf changes.
        operator: the operator's Stop/Resume (a console); None runs unattended.
        on_tick: called with the run's context after every tick (pacing, watching).

    Returns:
        The run's `RunResult`: outcome, reason, the listing's steps and the statistics.
    """
    strict = strict_mode(config.strict)
    strategy, seed, state_path = config.strategy, config.seed, config.state_path
    ours = project_errors()
    bus = EventBus()
    for listener in listeners:
        bus.subscribe(listener)
    ticks = 0
    if config.resume is None:
        ctx, ground = build_context(scenario, config, bus)
    else:
        ctx, ground, ticks = resume_context(config.resume, bus)
    watch_beliefs(ground, ctx)
    # viewers (`AttachingListener`s) get read-only access to the soil and the arm model
    bus.attach(scenario=scenario, ground=ground, arm=ctx.machine.arm)
    root = create_rex_tree(create_guards() if config.guards else ())
    tree = py_trees.trees.BehaviourTree(root)
    tree.setup(context=ctx, operator=operator)
    tick = _ticker(tree)
    nodes = preorder_nodes(root)
    last_tip = ""
    bus.tick = ticks
    bus.publish(TreeShapeEvent(tuple(node.as_json() for node in tree_shape(root))))
    last_snapshot: tuple[str, dict[str, str]] | None = None
    while ctx.outcome is None or ctx.path != "done":
        if ticks >= config.max_ticks:
            root.stop(Status.INVALID)
            ctx.outcome, ctx.reason = "halted", f"no outcome after {config.max_ticks} ticks"
            break
        bus.tick = ticks
        try:
            tick()
        except Exception as err:  # a fault in a leaf: halt the arm, keep the model and the log
            if strict and not isinstance(err, ours):
                raise
            if not isinstance(err, ours):
                bus.publish(ExceptionEvent(type(err).__name__, str(err), traceback.format_exc()))
            tip = root.tip()
            root.stop(Status.INVALID)  # terminate(INVALID) halts the command under way
            ctx.outcome = "halted"
            ctx.reason = (f"fault in {tip.name if tip is not None else 'the tree'}: "
                          f"{type(err).__name__}: {err}")
            with contextlib.suppress(Exception):  # stow if the machine still can
                safe_state(ctx)
            if state_path is not None:
                save_state(state_path, SavedRun(STATE_VERSION, ctx, ground, ticks, strategy, seed))
            bus.publish(OutcomeEvent(ctx.outcome, ctx.reason))
            ticks += 1
            break
        ticks += 1
        tip = root.tip()
        tip_name = tip.name if tip is not None else ""
        # one line per tick in a log: where the tree is, and the supervisor's running counts
        bus.publish(TickEvent(root.status.name, tip_name, ctx.tally.clips, ctx.link.passed,
                              ctx.tally.extensions))
        snapshot = snapshot_of(nodes)
        if snapshot != last_snapshot:  # the viewers replay the tree from these
            last_snapshot = snapshot
            bus.publish(TreeStatusEvent(*snapshot))
        if tip_name != last_tip:
            last_tip = tip_name
            text = py_trees.display.unicode_tree(root, show_status=True)
            bus.publish(TreeEvent(tip_name, text))
            if trace is not None:
                trace(text)
        if on_tick is not None:
            on_tick(ctx)
        if ctx.strike is not None and ctx.outcome in (None, "exposed"):
            _end_on_strike(root, ctx)  # an interlock no rulebook can turn off (issue 28)
            break
        if root.status == Status.FAILURE and (ctx.outcome is None or guard_halted(ctx)):
            root.stop(Status.INVALID)
            saved = SavedRun(STATE_VERSION, ctx, ground, ticks, strategy, seed)
            if config.guards and handle_halt(saved, operator, state_path):
                continue  # the operator resumed
            ctx.outcome, ctx.reason = "halted", halt_reason(ctx)
            bus.publish(OutcomeEvent(ctx.outcome, ctx.reason))
            break
        if ctx.steps and ctx.steps[-1].activity == "stop":
            ctx.path = "done"
    return _result(scenario, strategy, seed, ctx, ground, ticks)


def _end_on_strike(root: py_trees.behaviour.Behaviour, ctx: RunContext) -> None:
    """The first strike ends the dig: the arm stops, the tool goes off, the arm retreats."""
    strike = ctx.strike
    assert strike is not None
    root.stop(Status.INVALID)
    ctx.outcome = "struck"
    where = (f"believed there: {strike.believed}" if strike.believed_bounds is not None
             else "nothing was believed there")
    ctx.reason = f"the {strike.command} struck a buried object ({where}); nothing more is dug"
    ctx.bus.publish(HaltEvent(ctx.reason))
    with contextlib.suppress(Exception):  # retreat if the machine still can
        safe_state(ctx)
    ctx.bus.publish(OutcomeEvent(ctx.outcome, ctx.reason))


def _ticker(tree: py_trees.trees.BehaviourTree) -> Callable[[], None]:
    """One tick of the tree: `tree.tick` without the walk it makes for absent visitors.

    With no visitors or handlers, the walk of every node after the tick does nothing; its
    generators were 8 % of a paper run (measured).
    """
    if tree.visitors or tree.pre_tick_handlers or tree.post_tick_handlers:
        return tree.tick

    def tick() -> None:
        for _ in tree.root.tick():
            pass
        tree.count += 1

    return tick


def watch_beliefs(ground: SimulatedSite, ctx: RunContext) -> None:
    """Let the ground tell a planner's strike from a sensing one: what the supervisor believes."""
    zone_m = ctx.knowledge.rules.tolerance_zone_m
    ground.watch_beliefs(
        lambda: tuple(o.envelope.inflated(zone_m) for o in ctx.model.objects.values())
    )


def run_world(
    world: str | Path,
    config: RunConfig = DEFAULT_CONFIG,
    *,
    listeners: Sequence[Listener] = (),
    trace: Callable[[str], None] | None = None,
    operator: Operator | None = None,
    on_tick: Callable[[RunContext], None] | None = None,
) -> RunResult:
    """Load a world file (the one loader) and run it.

    Args:
        world: the world file (YAML; `load_scenario` checks it, RexError when it is bad).
        config: how to run it (`RunConfig`; default: volume control, paper1985, seed 0).
        listeners: as for `run_scenario`.
        trace: as for `run_scenario`.
        operator: as for `run_scenario`.
        on_tick: as for `run_scenario`.

    Returns:
        The run's `RunResult`.
    """
    return run_scenario(load_scenario(world), config, listeners=listeners, trace=trace,
                        operator=operator, on_tick=on_tick)


def _result(
    scenario: Scenario, strategy: str, seed: int, ctx: RunContext, ground: SimulatedSite,
    ticks: int,
) -> RunResult:
    metrics = ground.metrics()
    clearance = metrics.min_primary_clearance_m
    stats = RunStats(
        clips=ctx.tally.clips,
        passed=ctx.link.passed,
        extensions=ctx.tally.extensions,
        excavated_pct=metrics.excavated_pct,
        primary_pct=metrics.primary_pct,
        strikes=metrics.strikes,
        min_clearance_m=clearance if math.isfinite(clearance) else None,
        target_exposed_pct=metrics.target_exposed_pct,
        sim_time_s=ctx.clock_s,
        tool_changes=ctx.machine.tool_changes,
        ticks=ticks,
        model_disagreement_m=model_disagreement(ctx.model, ground.true_object_bounds()),
        floor_pct=metrics.floor.pct if metrics.floor is not None else None,
        time_floor_s=metrics.floor.time_s if metrics.floor is not None else None,
        halt_overhead_s=ctx.halt_overhead_s,
        strikes_undetected=metrics.strikes_by_cause.get("undetected", 0),
        strikes_misplaced=metrics.strikes_by_cause.get("misplaced", 0),
        strikes_planner=metrics.strikes_by_cause.get("planner", 0),
        true_exposed=metrics.target_exposed_pct >= TRULY_EXPOSED_PCT,
        predicted_strike_risk=ctx.risk.probability if ctx.risk is not None else 0.0,
        benches=ctx.benches,
        tool_floor_pct=metrics.floor.tool_pct if metrics.floor is not None else None,
    )
    strike = ctx.strike
    if strike is not None and metrics.first_strike is not None:
        strike = replace(strike, true_object=metrics.first_strike.name)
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
    )


def strike_risk(risk: StrikeRisk | None) -> dict[str, Any] | None:
    """The strike risk believed: its rate, its chance and the largest contributors (issue 29)."""
    if risk is None:
        return None
    return {"rate": round(risk.rate, 6), "probability": round(risk.probability, 6),
            "lines_per_m2": risk.lines_per_m2,
            "largest": [{"command": c.command, "rate": round(c.rate, 6)} for c in risk.largest()]}


def exposure_evidence(model: WorldModel) -> dict[str, Any] | None:
    """What the close views showed of the believed target and what they ruled out (issue 28)."""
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
