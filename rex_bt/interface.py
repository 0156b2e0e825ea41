"""The one narrow interface between the supervisor and the ground (the paper's file exchange).

Commands go in, reports come out; `CountingLink` counts every message across (`passed`).
A real REX implements `Ground` with drivers; `rex_bt.sim.SimulatedSite` is one implementation.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal, Protocol

from rex_bt.world.geometry import Cuboid
from robot.tools import registry
from robot.tools.registry import ToolName

Heading = Literal["down", "+x", "-x", "+y", "-y"]
# the axis each heading advances along (0 x, 1 y, 2 z)
HEADING_AXIS: dict[Heading, int] = {"down": 2, "+x": 0, "-x": 0, "+y": 1, "-y": 1}
# The tools, from their registry (robot.tools.registry): the fault kind (world file, `--fault`)
# failing each (the scanner's detail names one sensor; none fails the whole scanner), and the
# tools that damage what they touch.
FAULT_OF_TOOL: dict[str, str] = dict(registry.FAULT_OF_TOOL)
DESTRUCTIVE_TOOLS: frozenset[str] = registry.DESTRUCTIVE


Samples = tuple[tuple[float, ...], tuple[tuple[float, ...], ...]]  # (times_s, q)
_DEFERRED = ("times_s", "q")


@dataclass(frozen=True)
class TimedMotion:
    """A recorded arm motion, for the event stream: joint samples at simulated times.

    A motion may be made `deferred`: its samples are then worked out when first read (most
    recorded motions of a run without a log or a viewer never are; sampling them was 4 % of
    a run), the same values either way. Everything that reads them (equality, the state file,
    pickling, the log) sees the one motion.
    """

    tool: str
    duration_s: float
    times_s: tuple[float, ...]  # from the motion's start [s]
    q: tuple[tuple[float, ...], ...]  # one joint vector per time [rad, m]

    @classmethod
    def deferred(cls, tool: str, duration_s: float, make: Callable[[], Samples]) -> TimedMotion:
        """A motion whose (times_s, q) `make()` gives, called once, when they are first read.

        Args:
            tool: the tool mounted while it runs (as `tool`).
            duration_s: how long it runs [s] (as `duration_s`).
            make: returns (times_s, q); called at most once.

        Returns:
            The motion, equal to `TimedMotion(tool, duration_s, *make())`.
        """
        motion = object.__new__(cls)
        object.__setattr__(motion, "tool", tool)
        object.__setattr__(motion, "duration_s", duration_s)
        object.__setattr__(motion, "_make", make)
        return motion

    if not TYPE_CHECKING:  # hidden from mypy, which would then take any attribute name
        def __getattr__(self, name: str) -> tuple[float, ...] | tuple[tuple[float, ...], ...]:
            """The deferred samples, made now (only called for an attribute not yet set)."""
            make = self.__dict__.get("_make") if name in _DEFERRED else None
            if make is None:
                raise AttributeError(f"'{type(self).__name__}' object has no attribute '{name}'")
            times_s, q = make()
            object.__delattr__(self, "_make")  # so the attributes are in the eager order
            object.__setattr__(self, "times_s", times_s)
            object.__setattr__(self, "q", q)
            return times_s if name == "times_s" else q

    def __getstate__(self) -> dict[str, object]:
        """Its four fields, the samples made if deferred (state files, pickling, copies)."""
        return {"tool": self.tool, "duration_s": self.duration_s, "times_s": self.times_s,
                "q": self.q}

    def with_duration(self, duration_s: float) -> TimedMotion:
        """The same samples with another duration (still deferred if this one is).

        Args:
            duration_s: the new motion's duration [s].

        Returns:
            A new motion sharing this one's samples.
        """
        if "_make" not in self.__dict__:
            return TimedMotion(self.tool, duration_s, self.times_s, self.q)
        return TimedMotion.deferred(self.tool, duration_s, lambda: (self.times_s, self.q))


@dataclass(frozen=True)
class WorkPass:
    """One pass of a tool: the volume its cutting zone sweeps, how long it takes, the arm's way.

    `motion` is the joint trajectory that carries the pass out (the arm then rests at its end
    while the tool cuts for the rest of `duration_s`); None where no arm moves (a test's ground).
    """

    swept: Cuboid
    duration_s: float
    motion: TimedMotion | None = None


@dataclass(frozen=True)
class ScanCommand:
    """Sweep the scanner over `domain`'s top face with these sensors."""

    domain: Cuboid
    sensors: tuple[str, ...]
    sensor_z_m: float  # height of the sensor array in the site frame while sweeping [m]
    duration_s: float  # from the timed sweep trajectory
    passes: tuple[WorkPass, ...] = ()  # the sweep's lanes, each with its joint trajectory


@dataclass(frozen=True)
class WorkCommand:
    """Work `volume` with `tool` along `heading`, as these passes (the tool's local plan)."""

    tool: ToolName
    heading: Heading
    volume: Cuboid
    passes: tuple[WorkPass, ...]


Command = ScanCommand | WorkCommand


@dataclass(frozen=True)
class Observation:
    """A close view of an uncovered object (the air-knife head's camera): what it is, how bare.

    Measured, never the truth itself: the section carries the view's error, and the material
    class may be a look-alike's (steel for cast iron, plastic for clay tile).
    """

    section_m: tuple[float, float]  # width across its axis, height [m], as measured
    material: str  # the class as seen
    axis: int | None  # the axis it runs along (0 x, 1 y, 2 z); None for a block
    bare_m: tuple[tuple[float, float], ...]  # spans along `axis`, bare on top and both sides [m]
    sigma_m: float  # one-sigma error of the section measurement [m] (0: exact)
    confusion: float  # chance the class seen is a look-alike's (0: never)


@dataclass(frozen=True)
class Detection:
    """A sensed object: a cuboid with a per-face uncertainty [m]; never the true identity."""

    bounds: Cuboid
    uncertainty_m: float
    source: str  # sensor kind, or "contact" / "exposure" for what a tool found
    ferrous: bool | None = None  # what the magnetometer says, when it saw it
    scanned: Cuboid | None = None  # the domain of the scan that saw it (None: a tool found it)
    observed: Observation | None = None  # a tool's close view of what it uncovered


@dataclass(frozen=True)
class Contact:
    """A tool touched an object: where, and whether the tool is destructive there."""

    region: Cuboid
    tool: ToolName
    destructive: bool


@dataclass(frozen=True)
class Locate:
    """An electromagnetic locator's reading of the line its transmitter is on (the target).

    Where the line's centre is across its axis and in height, with one-sigma errors [m].
    """

    axis: int  # the line runs along x (0) or y (1)
    across_m: float  # its centre's coordinate across the axis, site frame [m]
    z_m: float  # its centre's height, site frame [m]
    sigma_across_m: float
    sigma_z_m: float


@dataclass(frozen=True)
class ScanReport:
    """What a scan found."""

    detections: tuple[Detection, ...]
    sensors_used: tuple[str, ...]
    faults: tuple[str, ...] = ()
    locates: tuple[Locate, ...] = ()  # the locator's reading, where the site has one


@dataclass(frozen=True)
class WorkReport:
    """What a work command did: passes completed, soil removed, objects touched or uncovered."""

    passes_done: int
    removed_m3: float
    contacts: tuple[Contact, ...]
    exposed: tuple[Detection, ...]
    halted: bool = False
    faults: tuple[str, ...] = ()


Report = ScanReport | WorkReport


@dataclass(frozen=True)
class JointState:
    """Where the ground says the arm's joints are, at the ground's clock."""

    t_s: float
    q: tuple[float, ...]  # one value per joint [rad, m]


@dataclass(frozen=True)
class SiteSensors:
    """The site's monitoring sensors (paper 2.3.2): gas detector, perimeter, tool self-health."""

    gas_ppm: float
    person_in_zone: bool
    tool_faults: tuple[str, ...] = ()  # "primary", "secondary", "scanner" or "scanner:<sensor>"


class Ground(Protocol):
    """What the supervisor may do to the site: send, let time pass, read the one reply, halt.

    The ground keeps the site's clock and carries the gas detector; nothing else is read from it.
    """

    def send(self, command: Command) -> None:
        """Start executing `command` (one at a time).

        Args:
            command: a `ScanCommand` or `WorkCommand`, its passes carrying their trajectories.
        """

    def advance(self, dt_s: float) -> None:
        """Let `dt_s` seconds of simulated time pass for the command under way.

        Args:
            dt_s: how long the command under way runs on [s], at least 0.
        """

    def poll(self) -> Report | None:
        """The report of the finished (or halted) command, once; None while it runs.

        Returns:
            The `ScanReport` or `WorkReport`, the first time it is asked for; else None.
        """

    def halt(self) -> None:
        """Stop the command under way where it is; its report says `halted`."""

    def move(self, motion: TimedMotion) -> None:
        """Drive the arm along a free motion from now, no tool working (a stow, a return).

        Between commands only; its time passes in `advance`, as a command's does.

        Args:
            motion: the timed joint trajectory, from where the last motion left the arm.
        """

    def move_base(self, x_m: float, y_m: float, yaw_rad: float) -> None:
        """Re-park the truck: the arm's base frame goes to (x, y, yaw) in the site frame.

        Sent with no command under way and the arm stowed (issue 24); the move's time passes
        by `advance` as a tool change's does.

        Args:
            x_m: the base's new x in the site frame [m].
            y_m: its new y [m].
            yaw_rad: its new heading about z [rad].
        """

    @property
    def now_s(self) -> float:
        """The site's clock: simulated or wall time since the run began [s]."""

    def gas_ppm(self, at_s: float | None = None) -> float:
        """What the site's gas detector reads at `at_s` (default now) [ppm].

        Args:
            at_s: the ground's time to read at [s]; None: now.

        Returns:
            The gas concentration [ppm].
        """


class MonitoredGround(Ground, Protocol):
    """A `Ground` with the site's monitoring sensors read together (paper 2.3.2)."""

    def sensors(self) -> SiteSensors:
        """Read the monitoring sensors now (not a command: it does not count as a message).

        Returns:
            The gas reading, whether a person is in the danger zone, the tools' faults.
        """

    def joint_state(self) -> JointState | None:
        """Where the arm's joints are now, as the ground measures them (None: it cannot tell).

        Returns:
            The joints and the time they were read at, or None.
        """


class CountingLink:
    """Wraps a `Ground` and counts messages: each command sent and each report received is one."""

    def __init__(self, ground: MonitoredGround) -> None:
        self._ground = ground
        self.sent = 0
        self.received = 0

    @property
    def passed(self) -> int:
        """Messages across the interface so far."""
        return self.sent + self.received

    def send(self, command: Command) -> None:
        """Send one command.

        Args:
            command: the command, passed on to the ground.
        """
        self.sent += 1
        self._ground.send(command)

    def advance(self, dt_s: float) -> None:
        """Time passes; no message.

        Args:
            dt_s: how long the ground's command runs on [s].
        """
        self._ground.advance(dt_s)

    def poll(self) -> Report | None:
        """Read the reply, counting it when there is one.

        Returns:
            The ground's report, or None while its command runs.
        """
        report = self._ground.poll()
        if report is not None:
            self.received += 1
        return report

    def halt(self) -> None:
        """A halt is a command too."""
        self.sent += 1
        self._ground.halt()

    def move(self, motion: TimedMotion) -> None:
        """Move the arm between commands; not counted, as the paper counts commands and replies.

        Args:
            motion: the free motion, passed on to the ground.
        """
        self._ground.move(motion)

    def move_base(self, x_m: float, y_m: float, yaw_rad: float) -> None:
        """Re-park the truck: a command, counted.

        Args:
            x_m: the base's new x in the site frame [m].
            y_m: its new y [m].
            yaw_rad: its new heading about z [rad].
        """
        self.sent += 1
        self._ground.move_base(x_m, y_m, yaw_rad)

    def sensors(self) -> SiteSensors:
        """Read the monitoring sensors; status monitoring, not counted in `passed`.

        Returns:
            The ground's `SiteSensors` reading.
        """
        return self._ground.sensors()

    def joint_state(self) -> JointState | None:
        """Read the arm's joint state; status monitoring, not counted in `passed`.

        Returns:
            The ground's `JointState`, or None when it cannot tell.
        """
        return self._ground.joint_state()
