"""What every leaf shares during a run: one object, handed to `setup()`, read everywhere."""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from typing import Any, cast

from py_trees.blackboard import Blackboard

from rex_bt.interface import CountingLink, ToolName
from rex_bt.knowledge.decisions import Decision
from rex_bt.knowledge.evaluation import Knowledge
from rex_bt.knowledge.fallbacks import Attempt
from rex_bt.knowledge.risk import StrikeRisk
from rex_bt.machine import Machine, TimedMotion
from rex_bt.record.bounds import MAX_TICK_S
from rex_bt.record.event_kinds import MotionEvent, StepEvent, WorldModelEvent, box
from rex_bt.record.events import EventBus
from rex_bt.record.results import Outcome, Step, Strike
from rex_bt.record.tally import Tally
from rex_bt.safety.interrupted import Interrupted
from rex_bt.safety.monitor import SafetyMonitor
from rex_bt.strategies import Piece, Strategy
from rex_bt.vocabulary import ActivityName, PathName
from rex_bt.world.geometry import Cuboid
from rex_bt.world.scenario_types import SiteSpec
from rex_bt.world.units import format_ft_in
from rex_bt.world_model.model import WorldModel
from rex_bt.world_model.objects import ModelChange

_RUN_IDS = itertools.count()  # each run's blackboard keys live in a namespace of their own


@dataclass
class RunContext:
    """The run's state: world model, knowledge, strategy, machine, the counted link, the clock.

    It holds no truth: `scenario` is the `SiteSpec` (site, tools, truck, faults, utility map).
    What the leaves hand each other lives on the blackboard, in the run's namespace, read and
    written by the leaves with declared access: `path`, `failure`, `attempts`, `alternatives`,
    `decision` (the plan being worked), `pieces` (its commands) and `pending` (the plan an
    evaluation left for the next plan leaf); the properties here read them for everyone else.
    """

    scenario: SiteSpec
    knowledge: Knowledge
    strategy: Strategy
    machine: Machine
    link: CountingLink
    bus: EventBus
    tally: Tally
    model: WorldModel
    max_tick_s: float = MAX_TICK_S
    clock_s: float = 0.0
    steps: list[Step] = field(default_factory=list)
    outcome: Outcome | None = None
    reason: str = ""
    min_planned_clearance_m: float = float("inf")
    safety: SafetyMonitor | None = None  # sensor readings, faults, halts (None: no guards)
    interrupted: Interrupted | None = None  # work a halt left undone
    tool_override: dict[ActivityName, ToolName] = field(default_factory=dict)  # health rules
    halt_overhead_s: float | None = None  # simulated time halts cost (None: never halted) [s]
    halt_q: tuple[float, ...] | None = None  # the arm where a halt stowed it from
    strike: Strike | None = None  # the first strike: the run ends `struck` (issue 28)
    # soil the reports say each tool removed [m^3]: the statistics a ground with no truth leaves
    removed_m3_by_tool: dict[str, float] = field(default_factory=dict)
    risk: StrikeRisk | None = None  # the strike risk believed, command by command (issue 29)
    benches: int = 0  # benches cut so an arm link fits the hole (issue 24)
    truck_moves: int = 0  # times the truck re-parked (issue 24)
    blackboard_ns: str = field(default_factory=lambda: f"/rex/run_{next(_RUN_IDS)}")

    def __post_init__(self) -> None:
        self.path = "start"
        Blackboard.set(f"{self.blackboard_ns}/failure", None)
        Blackboard.set(f"{self.blackboard_ns}/attempts", ())
        Blackboard.set(f"{self.blackboard_ns}/alternatives", ())
        Blackboard.set(f"{self.blackboard_ns}/decision", None)
        Blackboard.set(f"{self.blackboard_ns}/pieces", [])
        Blackboard.set(f"{self.blackboard_ns}/pending", None)

    def _read(self, key: str, default: Any = None) -> Any:
        """The run's blackboard value under `key`: the one place the context reads the board.

        The leaves read and write through their registered `Client`s; the context is read on
        every tick by every guard and condition, so it reads the store itself, without a
        client's per-access checks.
        """
        return Blackboard.storage.get(f"{self.blackboard_ns}/{key}", default)

    def release_blackboard(self) -> None:
        """Drop this run's keys, and its leaves' clients, from the process's blackboard.

        A campaign worker runs many runs in one process, and py_trees keeps every client
        (`Blackboard.clients`) and each key's readers and writers (`Blackboard.metadata`) until
        they are unregistered. The run's clients are those that use a key in its namespace;
        they are unregistered as `Client.unregister` does it, by their ids (the leaves of an
        activity's earlier subtrees are gone from the tree by now, their registrations not).
        """
        prefix = self.blackboard_ns + "/"
        records = Blackboard.metadata
        mine = {uid for key, meta in records.items() if key.startswith(prefix)
                for uid in itertools.chain(meta.read, meta.write, meta.exclusive)}
        for key in list(records):
            meta = records[key]
            meta.read -= mine
            meta.write -= mine
            meta.exclusive -= mine
            if not (meta.read or meta.write or meta.exclusive):
                del records[key]
        for uid in mine:
            Blackboard.clients.pop(uid, None)
        for name in [k for k in Blackboard.storage if k.startswith(prefix)]:
            Blackboard.unset(name)

    @property
    def failure(self) -> str | None:
        """Why the activity cannot go on now (the blackboard's `<namespace>/failure`), or None."""
        value = self._read("failure")
        return None if value is None else str(value)

    @failure.setter
    def failure(self, why: str | None) -> None:
        Blackboard.set(f"{self.blackboard_ns}/failure", why)

    @property
    def decision(self) -> Decision | None:
        """The decision being worked (`<namespace>/decision`), or None."""
        value = self._read("decision")
        return value if isinstance(value, Decision) else None

    @decision.setter
    def decision(self, decision: Decision | None) -> None:
        Blackboard.set(f"{self.blackboard_ns}/decision", decision)

    @property
    def pieces(self) -> list[Piece]:
        """The decision's commands, in working order (`<namespace>/pieces`)."""
        return cast(list[Piece], self._read("pieces", []))

    @pieces.setter
    def pieces(self, pieces: list[Piece]) -> None:
        Blackboard.set(f"{self.blackboard_ns}/pieces", pieces)

    @property
    def attempts(self) -> tuple[Attempt, ...]:
        """The run's plans that could not be worked, in order (`<namespace>/attempts`)."""
        return tuple(self._read("attempts", ()))

    @property
    def path(self) -> PathName:
        """The enabled path (paper 3.2.2): the blackboard's `<namespace>/path`."""
        return cast(PathName, self._read("path", "start"))

    @path.setter
    def path(self, activity: PathName) -> None:
        Blackboard.set(f"{self.blackboard_ns}/path", activity)

    def __getstate__(self) -> dict[str, Any]:
        """A saved run carries its blackboard keys with it."""
        prefix = self.blackboard_ns + "/"
        keys = {k[len(prefix):]: v for k, v in Blackboard.storage.items() if k.startswith(prefix)}
        return {**self.__dict__, "_blackboard_path": self.path, "_blackboard": keys}

    def __setstate__(self, state: dict[str, Any]) -> None:
        path = state.pop("_blackboard_path", "start")
        keys = state.pop("_blackboard", {})
        for key in ("decision", "pieces"):  # attributes in files saved before the blackboard
            if key in state:
                keys.setdefault(key, state.pop(key))
        self.__dict__.update(state)
        # a namespace of this process's own: the saved one may be a live run's here
        self.blackboard_ns = f"/rex/run_{next(_RUN_IDS)}"
        self.__post_init__()
        for key, value in keys.items():
            Blackboard.set(f"{self.blackboard_ns}/{key}", value)
        self.path = path

    def spend(self, dt_s: float) -> None:
        """Let `dt_s` [s] of simulated time pass on both clocks: the ground's, then ours.

        The one way time passes in a run, so the supervisor's clock never parts from the site's.
        """
        self.link.advance(dt_s)
        self.clock_s += dt_s
        self.bus.t_s = self.clock_s  # the listeners' time

    def add_halt_overhead(self, dt_s: float) -> None:
        """Count simulated time spent only because of a halt (stow, return, redone work)."""
        self.halt_overhead_s = (self.halt_overhead_s or 0.0) + dt_s

    def add_step(self, activity: str, region: str, reason: str, rule: str) -> Step:
        """One line of the explanation listing, published as a `step` event."""
        step = Step(len(self.steps) + 1, activity, region, reason, rule, self.clock_s)
        self.steps.append(step)
        domain = self.decision.domain if self.decision is not None else None
        self.bus.publish(StepEvent(
            step.n, activity, region, reason, rule,
            box(domain) if domain is not None and activity != "stop" else None,
            self.decision.heading if self.decision is not None else None,
        ))
        return step

    def publish_motion(self, motion: TimedMotion, t0_s: float | None = None,
                       swept: Cuboid | None = None) -> None:
        """A timed arm motion as a `motion` event (starting now unless `t0_s` is given)."""
        self.bus.publish(MotionEvent(
            motion.with_duration(round(motion.duration_s, 3)),  # deferred if it was
            round(self.clock_s if t0_s is None else t0_s, 3),
            None if swept is None else box(swept),
        ))

    def move_arm(self, motion: TimedMotion) -> None:
        """A free move between commands: the ground drives the arm along it; a `motion` event.

        The caller lets its time pass (`spend`, or a tool change's job).
        """
        self.link.move(motion)
        self.publish_motion(motion)

    def publish_changes(self, changes: list[ModelChange]) -> None:
        """World-model changes as events; a map the scan contradicted is a line of the listing."""
        for ch in changes:
            self.bus.publish(WorldModelEvent.of(ch.change, ch.name, ch.detail))
            if ch.change == "target_doubted":
                self.add_step(
                    "evaluate", ch.name,
                    f"uncovered {ch.detail['seen']} where {ch.name} was believed: it does not "
                    f"match the work order's record, so it is an obstruction; {ch.name} is "
                    f"believed where the map drew it again, within "
                    f"{format_ft_in(float(ch.detail['uncertainty_m']))}",  # type: ignore[arg-type]
                    "identity::mismatch")
            if ch.change == "target_moved":
                self.add_step("evaluate", ch.name, f"the target is {ch.detail['seen']}",
                              "identity::retarget")
            if ch.change == "map_disagreed":
                moved = ", ".join(f"{d:+.2f}" for d in ch.detail["scan_minus_map_m"])  # type: ignore[attr-defined]
                self.add_step(
                    "scan", ch.name,
                    f"map and scan disagree: {ch.name} found {ch.detail['source']} "
                    f"({moved}) m from the map, outside its stated "
                    f"{ch.detail['map_uncertainty_m']} m; believed where scanned, the mapped "
                    "place kept as possible", "scan::trust_scan_over_map",
                )
