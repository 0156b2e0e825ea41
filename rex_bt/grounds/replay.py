"""A ground that plays a recorded run's exchanges back: the seam proved without the simulator.

The supervisor drives it as it drives any `MonitoredGround`. Each command must be the one the
recording sent next (else `ReplayError`: the run is no longer the recorded one); each report
comes back when the clock reaches the time it came back then; the monitoring sensors read what
they read then. It knows no truth (no `TruthOracle`), so its run's result says the truth is
unknown, as a real site's would.
"""

from __future__ import annotations

from rex_bt.errors import RexError
from rex_bt.grounds.transcript import Exchange, Transcript, command_tool
from rex_bt.interface import Command, JointState, Report, SiteSensors, TimedMotion, WorkPass
from rex_bt.trajectory import pose_along, state_along

# how long past the recording's next exchange a run may still wait for its command's report
# before it has departed (a faithful replay polls it on the very tick; any wait is finite) [s]
DEPARTED_AFTER_S = 60.0


class ReplayError(RexError):
    """The supervisor sent what the recording did not: the replay cannot go on."""


class ReplayGround:
    """A `MonitoredGround` playing back a `Transcript`."""

    def __init__(self, transcript: Transcript) -> None:
        self.transcript = transcript
        self._now_s = 0.0
        self._next = 0  # the next exchange not yet played
        self._due: Exchange | None = None  # the report of the command under way
        self._held = False  # that report came back after a halt: not before the halt is sent
        self._sensors = SiteSensors(0.0, False)
        self._arm: tuple[tuple[WorkPass, ...], float] = ((), 0.0)  # passes, when they began
        self._arm_stopped_s: float | None = None  # a halt stops the joints where they are
        self._free: tuple[TimedMotion, float] | None = None  # a free move, when it began
        self._then: Exchange | None = None  # the recording's next exchange after the last send

    def _play_readings(self) -> None:
        """Take up every sensors reading recorded at or before now, in order."""
        ex = self.transcript.exchanges
        while self._next < len(ex) and ex[self._next].kind == "sensors" and \
                ex[self._next].t_s <= self._now_s:
            reading = ex[self._next].sensors
            assert reading is not None
            self._sensors = reading
            self._next += 1

    def _expect(self, kind: str, what: str = "") -> Exchange:
        self._play_readings()
        ex = self.transcript.exchanges
        found = ex[self._next] if self._next < len(ex) else None
        if found is None or found.kind != kind or found.what != what:
            was = f"{found.kind} {found.what}".strip() if found is not None else "the end"
            raise ReplayError(f"at {self._now_s:.1f} s the run asked {kind} {what}".rstrip()
                                 + f"; the recording has {was} next")
        self._next += 1
        return found

    def send(self, command: Command) -> None:
        """Take the command the recording sent next; its report falls due as it did.

        Args:
            command: the command; its tool must be the recording's next.

        Raises:
            ReplayError: the recording sent another tool's command next.
        """
        self._expect("send", command_tool(command))
        self._arm, self._arm_stopped_s, self._free = (command.passes, self._now_s), None, None
        self._due, self._held = None, False
        ex = self.transcript.exchanges
        # what the recording did next but read the sensors: the report, or a halt before it
        self._then = next((e for e in ex[self._next:] if e.kind != "sensors"), None)
        for i in range(self._next, len(ex)):  # its report, past readings and a halt before it
            if ex[i].kind == "report":
                self._due = ex[i]
                break
            self._held = self._held or ex[i].kind == "halt"

    def advance(self, dt_s: float) -> None:
        """Let `dt_s` seconds pass.

        Args:
            dt_s: how long the replay's clock runs on [s].
        """
        self._now_s += dt_s

    def poll(self) -> Report | None:
        """The report of the command under way, once the clock reaches its recorded time.

        Returns:
            The recorded report once its time has come, else None.

        Raises:
            ReplayError: the recording has something else before that report, or the run
                still waits long after the recording halted or ended.
        """
        self._play_readings()
        due = self._due
        if due is None or self._held:
            self._check_waiting()
            return None
        if self._now_s < due.t_s:
            return None
        ex = self.transcript.exchanges
        if self._next >= len(ex) or ex[self._next] is not due:
            was = ex[self._next].kind if self._next < len(ex) else "the end"
            raise ReplayError(f"at {self._now_s:.1f} s the run polled a report; the "
                                 f"recording has {was} next")
        self._next += 1
        self._due = None
        return due.report

    def _check_waiting(self) -> None:
        """A run still waiting for a report long after the recording halted, or ended, departed."""
        then = self._then
        since_s = then.t_s if then is not None else self._arm[1]
        if self._now_s > since_s + DEPARTED_AFTER_S:
            did = f"has {then.kind} at {then.t_s:.1f} s" if then is not None else "ends there"
            raise ReplayError(f"at {self._now_s:.1f} s the run still waits for its command's "
                              f"report; the recording {did}")

    def halt(self) -> None:
        """Halt as the recording did (the halted command's report was recorded after it).

        Raises:
            ReplayError: the recording did not halt here.
        """
        self._expect("halt")
        self._held = False
        self._arm_stopped_s = self._now_s

    def move(self, motion: TimedMotion) -> None:
        """Take the free move the recording made next; the joints follow it.

        Args:
            motion: the move; its tool must be the recording's next move's.

        Raises:
            ReplayError: the recording did something else next.
        """
        self._expect("move", motion.tool)
        self._free = (motion, self._now_s)

    def move_base(self, x_m: float, y_m: float, yaw_rad: float) -> None:
        """Re-park the truck where the recording did; the arm is stowed (no joints to tell).

        Args:
            x_m: the base's new x in the site frame [m].
            y_m: its new y [m].
            yaw_rad: its new heading [rad].

        Raises:
            ReplayError: the recording did not move the truck here.
        """
        self._expect("send", "truck")
        self._arm, self._arm_stopped_s = ((), self._now_s), None

    @property
    def now_s(self) -> float:
        """The replay's clock [s]."""
        return self._now_s

    def gas_ppm(self, at_s: float | None = None) -> float:
        """The gas reading recorded last [ppm].

        Args:
            at_s: ignored: the last recorded reading is the one there is.

        Returns:
            The gas concentration [ppm].
        """
        self._play_readings()
        return self._sensors.gas_ppm

    def joint_state(self) -> JointState | None:
        """The joints along the last command's or free move's trajectory, as a driven arm would.

        Returns:
            The joints along the trajectory, or None before any command.
        """
        if self._free is not None:
            return state_along(*self._free, self._now_s)
        passes, started_s = self._arm
        until_s = self._now_s if self._arm_stopped_s is None else self._arm_stopped_s
        q = pose_along(passes, until_s - started_s) if passes else None
        return JointState(self._now_s, tuple(float(v) for v in q)) if q is not None else None

    def sensors(self) -> SiteSensors:
        """The monitoring sensors as recorded at this time.

        Returns:
            The `SiteSensors` recorded last at or before now.
        """
        self._play_readings()
        return self._sensors
