"""Build a run: the supervisor's context from a world and a config, and the ground it works.

The ground comes from `RunConfig.ground`, a factory (`GroundFactory`): the simulator by default
(`simulated_ground`), or any `MonitoredGround` (a replay of a recorded run, a real site's
drivers). Only the simulator tells the truth (`rex_bt.oracle`).
"""

from __future__ import annotations

from collections.abc import Callable

from rex_bt.behaviours.context import RunContext
from rex_bt.interface import CountingLink, MonitoredGround
from rex_bt.knowledge.choose import make_knowledge
from rex_bt.knowledge.planning import ToolSizes
from rex_bt.knowledge.risk import StrikeRisk
from rex_bt.knowledge.rulebook import load_rulebook
from rex_bt.machine import Machine
from rex_bt.oracle import belief_watcher_of
from rex_bt.record.events import EventBus
from rex_bt.record.tally import Tally
from rex_bt.run.config import RunConfig
from rex_bt.safety.faults import FaultSchedule
from rex_bt.safety.monitor import SafetyMonitor
from rex_bt.sim.site import SimulatedSite
from rex_bt.strategies import make_strategy
from rex_bt.world.scenario_types import Scenario, SiteSpec
from rex_bt.world_model.model import WorldModel
from robot.tools.registry import label_of

GroundFactory = Callable[[Scenario, int], MonitoredGround]  # (world, seed) -> the ground


def simulated_ground(scenario: Scenario, seed: int) -> MonitoredGround:
    """The default ground: the simulator, with the world's true objects and soil.

    Args:
        scenario: the validated world; its truth goes to the ground only.
        seed: the sensor-noise seed.

    Returns:
        A `SimulatedSite`, which is also a `TruthOracle`.
    """
    return SimulatedSite(scenario, seed)


def tool_sizes(spec: SiteSpec, secondary_tool: str = "secondary") -> ToolSizes:
    """The tools' sizes as the planners need them, from the supervisor's spec.

    Args:
        spec: the supervisor's part of the world.
        secondary_tool: the rulebook's non-destructive tool (`keyhole.non_destructive_tool`);
            its element is the secondary work's when the truck carries it, else the air knife's.

    Returns:
        The `ToolSizes` the planners use.
    """
    t = spec.tools
    second = t.excavators().get(secondary_tool, t.secondary)
    return ToolSizes(
        (t.primary.reach_x_m, t.primary.reach_y_m, t.primary.reach_z_m),
        (second.reach_x_m, second.reach_y_m, second.reach_z_m),
        t.primary.tolerance_m,
        (t.scanner.head_x_m, t.scanner.head_y_m),
        t.scanner.standoff_m,
        min(s.accuracy_m for s in t.scanner.sensors),
        spec.sensors_may_miss,
        label_of(secondary_tool if secondary_tool in t.excavators() else "secondary"),
    )


def build_context(
    scenario: Scenario, config: RunConfig, bus: EventBus
) -> tuple[RunContext, MonitoredGround]:
    """Everything a run needs; the ground is returned apart, for the report's truth metrics.

    Args:
        scenario: the validated world (`load_scenario`).
        config: the run's strategy, rulebook, seed, limits and ground factory.
        bus: the event bus every leaf publishes on.

    Returns:
        The leaves' shared context and the ground (made by `config.ground`).

    Raises:
        RulebookError: the rulebook named by `config.rules` is missing or malformed.
    """
    rulebook = load_rulebook(config.rules)  # a campaign's worker is handed it parsed
    ground = (config.ground or simulated_ground)(scenario, config.seed)
    spec = scenario.spec  # all the supervisor may know; the truth stays with the ground
    tally = Tally()
    risk = StrikeRisk(spec.site.bounds, spec.tools.scanner.sensors, spec.sensors_may_miss,
                      spec.surveyed_attenuation_db_per_m, rulebook.risk.lines_per_m2)
    ctx = RunContext(
        scenario=spec,
        knowledge=make_knowledge(
            rulebook, tool_sizes(spec, rulebook.keyhole.non_destructive_tool), tally, risk),
        strategy=make_strategy(config.strategy),
        machine=Machine(spec, blend_waypoints=rulebook.motion.blend_waypoints,
                        find_grazes=rulebook.openings.widen,
                        serpentine=rulebook.motion.serpentine_layers,
                        cut_while_moving=rulebook.motion.cut_while_moving),
        link=CountingLink(ground),
        safety=SafetyMonitor(FaultSchedule.of(scenario)),  # the operator's `stop` events
        bus=bus,
        tally=tally,
        model=WorldModel(spec.site.bounds, spec.target_name),
        max_tick_s=config.max_tick_s,
        risk=risk,  # one ledger: the budget's, and the keyhole planner's cross slit
    )
    return ctx, ground


def watch_beliefs(ground: MonitoredGround, ctx: RunContext) -> None:
    """Let a ground that counts strikes by cause see what the supervisor believes (issue 13).

    Args:
        ground: the run's ground; one that is no `BeliefWatcher` is left alone.
        ctx: the run's context, whose world model is read at each strike.
    """
    watcher = belief_watcher_of(ground)
    if watcher is None:
        return
    zone_m = ctx.knowledge.rules.tolerance_zone.width_m
    watcher.watch_beliefs(
        lambda: tuple(o.envelope.inflated(zone_m) for o in ctx.model.objects.values())
    )
