"""What crossed a ground's interface in one run, in order and with the ground's clock.

`TranscriptRecorder` wraps any `MonitoredGround` and keeps every command sent, every report
polled, every halt and every reading of the monitoring sensors that differs from the last; a
`ReplayGround` (`replay.py`) plays the transcript back to a supervisor without the ground.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

from rex_bt.interface import (
    Command,
    JointState,
    MonitoredGround,
    Report,
    ScanCommand,
    SiteSensors,
    TimedMotion,
)

ExchangeKind = Literal["send", "report", "halt", "move", "sensors"]


@dataclass(frozen=True)
class Exchange:
    """One message or reading at the ground's clock [s]."""

    kind: ExchangeKind
    t_s: float
    what: str = ""  # a command's tool ("scanner" for a scan), a free move's mounted tool
    report: Report | None = None
    sensors: SiteSensors | None = None


@dataclass
class Transcript:
    """A run's exchanges with its ground, in the order they happened."""

    world: str
    seed: int
    exchanges: list[Exchange] = field(default_factory=list)


def command_tool(command: Command) -> str:
    """The tool a command works (a scan's is the scanner).

    Args:
        command: a scan or work command.

    Returns:
        The tool's name.
    """
    return "scanner" if isinstance(command, ScanCommand) else command.tool


class TranscriptRecorder:
    """A `MonitoredGround` that passes everything on to its inner ground and writes it down."""

    def __init__(self, ground: MonitoredGround, transcript: Transcript) -> None:
        self.inner = ground  # `oracle_of` finds the inner ground's truth through this
        self.transcript = transcript
        self._last_sensors: SiteSensors | None = None

    def _note(self, exchange: Exchange) -> None:
        self.transcript.exchanges.append(exchange)

    def send(self, command: Command) -> None:
        """Send `command` on, noting its tool.

        Args:
            command: the command, passed on.
        """
        self._note(Exchange("send", self.inner.now_s, command_tool(command)))
        self.inner.send(command)

    def advance(self, dt_s: float) -> None:
        """Let time pass at the ground.

        Args:
            dt_s: how long the ground's command runs on [s].
        """
        self.inner.advance(dt_s)

    def poll(self) -> Report | None:
        """The ground's reply, noted when there is one.

        Returns:
            The ground's report, or None while its command runs.
        """
        report = self.inner.poll()
        if report is not None:
            self._note(Exchange("report", self.inner.now_s, report=report))
        return report

    def halt(self) -> None:
        """Halt the ground's command, noted."""
        self._note(Exchange("halt", self.inner.now_s))
        self.inner.halt()

    def move(self, motion: TimedMotion) -> None:
        """Move the arm between commands, noted with its tool.

        Args:
            motion: the free motion, passed on.
        """
        self._note(Exchange("move", self.inner.now_s, motion.tool))
        self.inner.move(motion)

    def move_base(self, x_m: float, y_m: float, yaw_rad: float) -> None:
        """Re-park the truck at the ground, noted as a send of the truck.

        Args:
            x_m: the base's new x in the site frame [m].
            y_m: its new y [m].
            yaw_rad: its new heading [rad].
        """
        self._note(Exchange("send", self.inner.now_s, "truck"))
        self.inner.move_base(x_m, y_m, yaw_rad)

    @property
    def now_s(self) -> float:
        """The ground's clock [s]."""
        return self.inner.now_s

    def gas_ppm(self, at_s: float | None = None) -> float:
        """The ground's gas reading, noted as a sensors reading when it changed.

        Args:
            at_s: the ground's time to read at [s]; None: now (then noted).

        Returns:
            The gas concentration [ppm].
        """
        return self.sensors().gas_ppm if at_s is None else self.inner.gas_ppm(at_s)

    def joint_state(self) -> JointState | None:
        """The ground's joint state (not noted: a replay follows the commands' trajectories).

        Returns:
            The inner ground's `JointState`, or None.
        """
        return self.inner.joint_state()

    def sensors(self) -> SiteSensors:
        """The ground's monitoring sensors, noted when they differ from the last reading.

        Returns:
            The inner ground's `SiteSensors`.
        """
        reading = self.inner.sensors()
        if reading != self._last_sensors:
            self._last_sensors = reading
            self._note(Exchange("sensors", self.inner.now_s, sensors=reading))
        return reading
