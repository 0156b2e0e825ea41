"""The tick loop: build the run from a scenario, tick the tree to the end, collect the result."""

from __future__ import annotations

import contextlib
import traceback
from collections.abc import Callable, Sequence
from pathlib import Path

import py_trees
from py_trees.common import Status

from rex_bt.behaviours.context import RunContext
from rex_bt.errors import project_errors, strict_mode
from rex_bt.interface import MonitoredGround
from rex_bt.oracle import oracle_of
from rex_bt.record.event_kinds import (
    ExceptionEvent,
    HaltEvent,
    OutcomeEvent,
    StrikeEvent,
    TickEvent,
    TreeEvent,
    TreeShapeEvent,
    TreeStatusEvent,
)
from rex_bt.record.events import EventBus, Listener
from rex_bt.record.results import RunResult
from rex_bt.record.tree_data import (
    TreeText,
    feedback_of,
    preorder_nodes,
    snapshot_of,
    status_of,
    tree_shape,
)
from rex_bt.run import tree_tick
from rex_bt.run.build import build_context, watch_beliefs
from rex_bt.run.config import RunConfig
from rex_bt.run.halting import guard_halted, halt_reason, handle_halt, safe_state
from rex_bt.run.result import run_result
from rex_bt.run.resume import resume_context
from rex_bt.run.saved import SavedRun
from rex_bt.run.state import STATE_VERSION, save_state
from rex_bt.run.trees import create_rex_tree
from rex_bt.safety.guards import create_guards
from rex_bt.safety.operator import Operator
from rex_bt.world.scenario import load_scenario
from rex_bt.world.scenario_types import Scenario

_HERE = Path(__file__).resolve().parent.parent  # the rex_bt package
# the repository's worlds/ (a checkout or an editable install), else the copy a wheel carries
DEFAULT_CONFIG = RunConfig()
PAPER_EXAMPLE = next(
    (p for p in (_HERE.parent / "worlds" / "paper_example.yaml",
                 _HERE / "worlds" / "paper_example.yaml") if p.is_file()),
    _HERE.parent / "worlds" / "paper_example.yaml",
)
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

    Raises:
        Exception: a bug in a leaf, with `config.strict` (else the run ends halted).
        StateError: a halt's state cannot be saved (`config.state_path`).
    """
    strict = strict_mode(config.strict)
    strategy, seed, state_path = config.strategy, config.seed, config.state_path
    ours = project_errors()
    ctx, ground, ticks = _start(scenario, config, listeners)
    bus = ctx.bus
    root = create_rex_tree(create_guards() if config.guards else (),
                           movable=scenario.truck.movable)
    tree = py_trees.trees.BehaviourTree(root)
    tree.setup(context=ctx, operator=operator)
    tick = _ticker(tree)
    watch = _TreeWatch(root, bus, trace)
    bus.tick = ticks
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
            _halt_on_fault(err, root, ctx, ours)
            if state_path is not None:
                save_state(state_path, SavedRun(STATE_VERSION, ctx, ground, ticks, strategy, seed))
            bus.publish(OutcomeEvent(ctx.outcome or "halted", ctx.reason))
            ticks += 1
            break
        ticks += 1
        watch.after_tick(ctx)
        if on_tick is not None:
            on_tick(ctx)
        if ctx.strike is not None and ctx.outcome in (None, "exposed"):
            _end_on_strike(root, ctx, ground)  # an interlock no rulebook can turn off (issue 28)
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
    result = run_result(scenario, strategy, seed, ctx, ground, ticks)
    ctx.release_blackboard()  # the next run in this process starts from a clean board
    return result


def _start(scenario: Scenario, config: RunConfig, listeners: Sequence[Listener],
           ) -> tuple[RunContext, MonitoredGround, int]:
    """The run's context and ground on a new event bus (a resumed run's own), ticks so far."""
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
    bus.attach(scenario=scenario, ground=ground, truth=oracle_of(ground), arm=ctx.machine.arm)
    return ctx, ground, ticks


class _TreeWatch:
    """What the tree shows after each tick, published: the tick line, statuses, the tree drawn."""

    def __init__(self, root: py_trees.behaviour.Behaviour, bus: EventBus,
                 trace: Callable[[str], None] | None) -> None:
        self.root, self.bus, self.trace = root, bus, trace
        self.nodes = preorder_nodes(root)
        self.text = TreeText(root)
        self.last_tip = ""
        self.last_snapshot: tuple[str, dict[str, str]] | None = None
        self.last_seen: tuple[tuple[object, ...], tuple[object, ...]] | None = None
        bus.publish(TreeShapeEvent(tuple(node.as_json() for node in tree_shape(root))))

    def after_tick(self, ctx: RunContext) -> None:
        """One line per tick in a log (where the tree is, the running counts), and changes."""
        root, bus = self.root, self.bus
        tip = root.tip()
        tip_name = tip.name if tip is not None else ""
        bus.publish(TickEvent(root.status.name, tip_name, ctx.tally.clips, ctx.link.passed,
                              ctx.tally.extensions))
        # the snapshot is a function of the nodes' statuses and messages: while neither
        # changed (most ticks), it did not either
        seen = (tuple(map(status_of, self.nodes)), tuple(map(feedback_of, self.nodes)))
        if seen != self.last_seen:
            self.last_seen = seen
            snapshot = snapshot_of(self.nodes)
            if snapshot != self.last_snapshot:  # the viewers replay the tree from these
                self.last_snapshot = snapshot
                bus.publish(TreeStatusEvent.of(*snapshot))
        if tip_name != self.last_tip:
            self.last_tip = tip_name
            text = self.text.draw()
            bus.publish(TreeEvent(tip_name, text))
            if self.trace is not None:
                self.trace(text)


def _halt_on_fault(err: Exception, root: py_trees.behaviour.Behaviour, ctx: RunContext,
                   ours: tuple[type[Exception], ...]) -> None:
    """A fault in a leaf: stop the tree (halting the command under way), stow, say why."""
    if not isinstance(err, ours):  # a bug, kept whole in the log
        ctx.bus.publish(ExceptionEvent(type(err).__name__, str(err), traceback.format_exc()))
    tip = root.tip()
    refused = ""
    try:
        root.stop(Status.INVALID)  # terminate(INVALID) halts the command under way
    except ours as halt_err:  # the ground refused the halt too: say so, keep the model and log
        refused = f"; the halt then failed too: {type(halt_err).__name__}: {halt_err}"
    ctx.outcome = "halted"
    ctx.reason = (f"fault in {tip.name if tip is not None else 'the tree'}: "
                  f"{type(err).__name__}: {err}{refused}")
    with contextlib.suppress(Exception):  # stow if the machine still can
        safe_state(ctx)


def _end_on_strike(root: py_trees.behaviour.Behaviour, ctx: RunContext,
                   ground: MonitoredGround) -> None:
    """The first strike ends the dig: the arm stops, the tool goes off, the arm retreats.

    The `strike` event names the object struck from the truth, where the ground has one (the
    runner holds the ground for the report, as the result's `strike.true_object`); the
    supervisor never reads it.
    """
    strike = ctx.strike
    assert strike is not None
    truth = oracle_of(ground)
    first = truth.metrics().first_strike if truth is not None else None
    ctx.bus.emit(StrikeEvent.KIND, command=strike.command, contact=dict(strike.contact),
                 believed=strike.believed, true_object=first.name if first is not None else None)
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
    generators were 8 % of a paper run (measured). The tick itself is then plain calls
    (`tree_tick.tick`), unless py_trees' debug logging is on.
    """
    if tree.visitors or tree.pre_tick_handlers or tree.post_tick_handlers:
        return tree.tick

    def tick() -> None:
        if tree_tick.debugging():
            for _ in tree.root.tick():
                pass
        else:
            tree_tick.tick(tree.root)
        tree.count += 1

    return tick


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
