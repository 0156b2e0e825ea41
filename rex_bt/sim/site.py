"""`SimulatedSite`: the ground truth behind the `Ground` interface (the paper's simulator)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from rex_bt.interface import (
    FAULT_OF_TOOL,
    Command,
    Contact,
    JointState,
    Observation,
    Report,
    ScanCommand,
    ScanReport,
    SiteSensors,
    TimedMotion,
    WorkCommand,
    WorkPass,
    WorkReport,
)
from rex_bt.sim.close_view import observe
from rex_bt.sim.errors import SimulationError
from rex_bt.sim.floor import exposure_floor
from rex_bt.sim.locator import locate
from rex_bt.sim.metrics import GAS_PEAK_PPM, ExposureShell, FirstStrike, GasModel, GroundMetrics
from rex_bt.sim.monitoring import person_in_zone, tool_faults
from rex_bt.sim.realistic import clutter_field, world_seed
from rex_bt.sim.sensors import detect_named
from rex_bt.sim.soil import SoilGrid
from rex_bt.sim.truth import TrueObjects
from rex_bt.sim.work import DESTRUCTIVE_TOOLS, ExposureLog, execute_pass
from rex_bt.trajectory import pose_along, state_along
from rex_bt.world.geometry import Cuboid
from rex_bt.world.scenario_types import BuriedObject, Scenario

SCANNER_FAULT = FAULT_OF_TOOL["scanner"]
STRIKE_FAULT = "strike"  # a work report's fault when the destructive tool hit an object
_TIME_EPS_S = 1e-9
STRIKE_CAUSES = ("planner", "misplaced", "undetected")  # worst first, when a pass hits several
BeliefZones = Callable[[], tuple[Cuboid, ...]]


class _WorkJob:
    """A work command under way: passes done, time into it, what it found so far."""

    def __init__(self, command: WorkCommand):
        self.command = command
        self.elapsed_s = 0.0
        # Completion is judged on cumulative time so advance(2) + advance(3) == advance(5).
        self.ends_s = np.cumsum([p.duration_s for p in command.passes]).tolist()
        self.done = 0
        self.removed_m3 = 0.0
        self.contacts: list[Contact] = []
        self.exposure = ExposureLog()
        self.faults: list[str] = []


class _ScanJob:
    """A scan under way: it reports only when its sweep time has elapsed."""

    def __init__(self, command: ScanCommand, started_s: float):
        self.command = command
        self.started_s = started_s
        self.elapsed_s = 0.0


class SimulatedSite:
    """The true site: soil grid, buried objects and sensors; one command at a time."""

    def __init__(self, scenario: Scenario, seed: int):
        self.scenario = scenario
        self.truth = TrueObjects(scenario.objects)
        self.soil = SoilGrid(scenario.site.bounds, scenario.soil_resolution_m, self.truth.objects)
        # Realistic draws are keyed by the world as well as the seed: worlds run with one seed
        # (a campaign's) must not share their sensors' luck by object name. The ideal ground's
        # noise keeps the seed alone (the paper example's record is pinned to it).
        self._seed = (world_seed(seed, scenario.name) if scenario.physics.sensing == "realistic"
                      else seed)
        self._now_s = 0.0
        self._job: _WorkJob | _ScanJob | None = None
        self._report: Report | None = None
        self._strikes_by_object: dict[str, int] = {o.name: 0 for o in self.truth.objects}
        self._strikes = 0
        self._strikes_by_cause = dict.fromkeys(STRIKE_CAUSES, 0)
        self._reported: set[str] = set()  # true objects some scan has reported
        self._belief_zones: BeliefZones | None = None
        self.physics = scenario.physics
        self.clutter = (clutter_field(self._seed, scenario.site.bounds, scenario.physics)
                        if scenario.physics.sensing == "realistic" else ())
        self._min_primary_clearance_m = float("inf")
        # the arm's way through the last command and how far along it the joints are
        self._arm_passes: tuple[WorkPass, ...] = ()
        self._arm_elapsed_s = 0.0
        self._free: tuple[TimedMotion, float] | None = None  # a free move, when it began [s]
        t = scenario.truck
        self.base_pose = (t.x_m, t.y_m, t.yaw_rad)  # where the truck is parked now [m, m, rad]
        self.first_strike: FirstStrike | None = None  # the truth of the run's first strike
        self._gas = GasModel()
        for fault in scenario.faults:
            if fault.kind == "gas":  # an injected leak reads like a struck line, or :LEVEL ppm
                self._gas.strike(fault.at_s, float(fault.detail) if fault.detail else GAS_PEAK_PPM)
        target = scenario.target
        self.exposure_shell = ExposureShell(self.soil, target, self.truth.objects.index(target) + 1)
        self.floor = exposure_floor(self.soil, self.truth.objects, target, scenario.tools)

    # --- the Ground protocol --------------------------------------------------------------------

    def send(self, command: Command) -> None:
        """Start `command`; one at a time, and the previous report must have been polled."""
        if self._job is not None:
            raise SimulationError(
                f"a {type(self._job.command).__name__} is still running; "
                "advance until it finishes, or halt it, then poll"
            )
        if self._report is not None:
            raise SimulationError("the previous command's report has not been polled yet")
        self._free = None
        if isinstance(command, WorkCommand):
            carried = self.scenario.tools.excavators()
            if command.tool not in carried:
                raise SimulationError(
                    f"work needs an excavating tool on the truck ({', '.join(carried)}), "
                    f"got {command.tool!r}"
                )
            bad = [p.duration_s for p in command.passes if not p.duration_s >= 0.0]
            if bad:
                raise SimulationError(f"pass durations must be >= 0 s, got {bad}")
            self._job = _WorkJob(command)
        elif isinstance(command, ScanCommand):
            if not command.duration_s >= 0.0:
                raise SimulationError(f"scan duration must be >= 0 s, got {command.duration_s}")
            self._job = _ScanJob(command, self._now_s)
        else:
            raise SimulationError(f"unknown command type {type(command).__name__}")

    def advance(self, dt_s: float) -> None:
        """Let `dt_s` [s] pass: complete the passes (or the scan) whose time has come."""
        if not dt_s >= 0.0:
            raise SimulationError(f"time only runs forward: dt_s must be >= 0, got {dt_s}")
        job = self._job
        if isinstance(job, _WorkJob):
            self._advance_work(job, dt_s)
        elif isinstance(job, _ScanJob):
            job.elapsed_s += dt_s
            if job.command.duration_s <= job.elapsed_s + _TIME_EPS_S:
                self._finish_scan(job)
        if job is not None:  # the joints follow the command's trajectory (stopped at its end)
            self._arm_passes, self._arm_elapsed_s = job.command.passes, job.elapsed_s
        self._now_s += dt_s

    def move(self, motion: TimedMotion) -> None:
        """Drive the arm along a free motion from now; only between commands."""
        if self._job is not None:
            running = type(self._job.command).__name__
            raise SimulationError(f"the arm cannot move freely: a {running} is still running")
        if not motion.duration_s >= 0.0:
            raise SimulationError(f"a move's duration must be >= 0 s, got {motion.duration_s}")
        self._free = (motion, self._now_s)

    def poll(self) -> Report | None:
        """Return the finished command's report, once; None while running or when none waits."""
        report, self._report = self._report, None
        return report

    def halt(self) -> None:
        """Stop the command under way; a work report says `halted`, a scan reports nothing seen."""
        job = self._job
        if isinstance(job, _WorkJob):
            self._finish_work(job, halted=True)
        elif isinstance(job, _ScanJob):
            self._job = None
            self._report = ScanReport(detections=(), sensors_used=(), faults=("halted",))

    # --- execution --------------------------------------------------------------------------------

    def _advance_work(self, job: _WorkJob, dt_s: float) -> None:
        start_s = self._now_s - job.elapsed_s  # when the command started
        job.elapsed_s += dt_s
        fault = FAULT_OF_TOOL[job.command.tool]
        while job.done < len(job.ends_s):
            pass_start_s = start_s + (job.ends_s[job.done - 1] if job.done else 0.0)
            pass_end_s = start_s + job.ends_s[job.done]
            due = job.ends_s[job.done] <= job.elapsed_s + _TIME_EPS_S
            if self._active(fault, pass_start_s, min(pass_end_s, start_s + job.elapsed_s)):
                # The tool failed during this pass: it stops there and its soil stays.
                job.faults.append(fault)
                self._finish_work(job, halted=True)
                return
            if not due:
                return
            if self._complete_pass(job, pass_end_s):
                # A strike stops the tool at once (its contact sensing): nothing more is dug.
                job.faults.append(STRIKE_FAULT)
                self._finish_work(job, halted=True)
                return
        self._finish_work(job, halted=False)

    def _active(self, kind: str, from_s: float, to_s: float, detail: str | None = None) -> bool:
        """Tell whether a fault of `kind` (and `detail`) is on at any time in [from_s, to_s]."""
        if not self.scenario.faults:  # most worlds: asked every pass of every tick
            return False
        return any(
            f.kind == kind
            and (detail is None or f.detail == detail)
            and f.at_s <= to_s
            and (f.until_s is None or f.until_s > from_s)
            for f in self.scenario.faults
        )

    def _complete_pass(self, job: _WorkJob, at_s: float) -> bool:
        """Work the next pass; True when the destructive tool struck an object in it."""
        tool = job.command.tool
        result = execute_pass(self.soil, self.truth, tool, job.command.passes[job.done].swept)
        job.done += 1
        job.removed_m3 += result.removed_m3
        job.contacts.extend(result.contacts)
        job.exposure.add(result.exposed)
        if tool in DESTRUCTIVE_TOOLS:
            self._min_primary_clearance_m = min(self._min_primary_clearance_m, result.clearance_m)
            if result.contacted:
                self._strikes += 1
                self._strikes_by_cause[self._strike_cause(result.contacts, result.contacted)] += 1
                for name in sorted(set(result.contacted)):
                    self._strikes_by_object[name] += 1
                    if next(o for o in self.truth.objects if o.name == name).carries_gas:
                        self._gas.strike(at_s)
                        if "gas_leak" not in job.faults:
                            job.faults.append("gas_leak")
                if self.first_strike is None:
                    self.first_strike = FirstStrike(sorted(set(result.contacted))[0], at_s)
                return True
        return False

    def _finish_work(self, job: _WorkJob, halted: bool) -> None:
        self._job = None
        self._report = WorkReport(
            passes_done=job.done,
            removed_m3=job.removed_m3,
            contacts=tuple(job.contacts),
            exposed=job.exposure.detections(self.soil, self._close_view),
            halted=halted,
            faults=tuple(job.faults),
        )

    def _close_view(self, object_id: int) -> Observation:
        """The camera's view of an object the command left partly bare."""
        return observe(self.soil, self.truth.by_id(object_id), object_id, self.physics,
                       self._seed)

    def failed_sensors(self, at_s: float) -> frozenset[str]:
        """Return the sensor kinds a `scanner_fault` disables at `at_s` (no detail: all of them)."""
        kinds = {s.kind for s in self.scenario.tools.scanner.sensors}
        return frozenset(
            k
            for k in kinds
            if self._active(SCANNER_FAULT, at_s, at_s, k)
            or self._active(SCANNER_FAULT, at_s, at_s, "")
        )

    def _finish_scan(self, job: _ScanJob) -> None:
        self._job = None
        fitted = {s.kind: s for s in self.scenario.tools.scanner.sensors}
        failed = self.failed_sensors(job.started_s)
        faults: list[str] = []
        working = []
        for name in job.command.sensors:
            if name not in fitted:
                faults.append(f"{name}: not fitted (fitted: {', '.join(sorted(fitted))})")
            elif name in failed:
                faults.append(f"{name}: failed")
            else:
                working.append(fitted[name])
        named = detect_named(self.truth.objects, tuple(working), job.command, self._seed,
                             self.physics, self._live_clutter())
        self._reported.update(name for name, _ in named)
        spec = self.physics.locator
        reading = (locate(self.scenario.target, spec, self._seed, job.command.sensor_z_m)
                   if spec is not None else None)
        self._report = ScanReport(
            detections=tuple(d for _, d in named),
            sensors_used=tuple(s.kind for s in working),
            faults=tuple(faults),
            locates=(reading,) if reading is not None else (),
        )

    def _live_clutter(self) -> tuple[BuriedObject, ...]:
        """Clutter echoes still in the soil (the tools carried away the rest)."""
        removed = self.soil.removed_by
        out = []
        for echo in self.clutter:
            cells = self.soil.index_box(echo.bounds)
            if cells is None or not removed[cells].all():
                out.append(echo)
        return tuple(out)

    # --- strikes by cause (issue 13) ------------------------------------------------------------

    def watch_beliefs(self, zones: BeliefZones | None) -> None:
        """Give the strike counter what the supervisor believes, to tell whose fault a strike is.

        `zones()` returns where the supervisor believed an object might be, grown by the
        destructive tool's tolerance. Not saved with the ground: the wiring attaches it again.
        """
        self._belief_zones = zones

    def _strike_cause(self, contacts: tuple[Contact, ...], names: tuple[str, ...]) -> str:
        """Whose fault a strike pass is: the worst cause among the objects it hit.

        `planner` if the tool hit inside a believed zone, else `misplaced` if a scan had reported
        the object, else `undetected`.
        """
        zones = self._belief_zones() if self._belief_zones is not None else ()
        causes = set()
        for contact, name in zip(contacts, names, strict=True):
            if any(contact.region.overlaps(z) for z in zones):
                causes.add("planner")
            else:
                causes.add("misplaced" if name in self._reported else "undetected")
        return next(c for c in STRIKE_CAUSES if c in causes)

    def __getstate__(self) -> dict[str, Any]:
        """A saved ground leaves the supervisor's belief probe behind (it is not data)."""
        return {**self.__dict__, "_belief_zones": None}

    # --- truth, for the report and the viewer only ---------------------------------------------

    @property
    def now_s(self) -> float:
        """Simulated time since the site was created [s]."""
        return self._now_s

    def move_base(self, x_m: float, y_m: float, yaw_rad: float) -> None:
        """Re-park the truck: the arm's base goes to (x, y, yaw); the arm is stowed there."""
        if self._job is not None:
            raise SimulationError("the truck cannot move while a command runs")
        self.base_pose = (float(x_m), float(y_m), float(yaw_rad))
        self._arm_passes, self._arm_elapsed_s = (), 0.0  # stowed: no trajectory under way

    @property
    def busy(self) -> bool:
        """True while a command runs."""
        return self._job is not None

    def gas_ppm(self, at_s: float | None = None) -> float:
        """What a gas detector at the site reads [ppm] (a strike on a gas line raises it)."""
        return self._gas.ppm(self._now_s if at_s is None else at_s)

    def sensors(self) -> SiteSensors:
        """Read the gas detector, the perimeter sensor and the tools' self-tests now."""
        now, faults = self._now_s, self.scenario.faults
        return SiteSensors(self._gas.ppm(now), person_in_zone(faults, now),
                           tool_faults(faults, now))

    def joint_state(self) -> JointState | None:
        """Where the joints are along the last command's or free move's trajectory (None: none)."""
        if self._free is not None:
            return state_along(*self._free, self._now_s)
        q = pose_along(self._arm_passes, self._arm_elapsed_s) if self._arm_passes else None
        return JointState(self._now_s, tuple(float(v) for v in q)) if q is not None else None

    def metrics(self) -> GroundMetrics:
        """Return the truth metrics so far."""
        removed = self.soil.excavated_m3
        by_tool = self.soil.excavated_m3_by_tool()
        return GroundMetrics(
            excavated_pct=100.0 * removed / self.soil.site_volume_m3,
            primary_pct=100.0 * sum(v for t, v in by_tool.items() if t in DESTRUCTIVE_TOOLS)
            / removed if removed > 0 else 0.0,
            removed_m3_by_tool=by_tool,
            strikes=self._strikes,
            strikes_by_object=dict(self._strikes_by_object),
            strikes_by_cause=dict(self._strikes_by_cause),
            min_primary_clearance_m=self._min_primary_clearance_m,
            target_exposed_pct=self.exposure_shell.cleared_pct(self.soil),
            gas_ppm=self._gas.ppm(self._now_s),
            sim_time_s=self._now_s,
            floor=self.floor,
            first_strike=self.first_strike,
        )

    def true_object_bounds(self) -> dict[str, Cuboid]:
        """Each true object's bounds by name, for end-of-run model agreement checks."""
        return {o.name: o.bounds for o in self.truth.objects}
