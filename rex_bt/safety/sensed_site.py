"""The site's monitoring sensors behind the `Ground` interface: gas detector, perimeter, self-test.

`SensedSite` wraps the simulated ground and adds `sensors()`: the gas reading comes from the
ground's own gas model (a strike on a gas line raises it), the perimeter and the tools' self-tests
from the fault schedule. A real REX would read the same three from its instruments.
"""

from __future__ import annotations

from rex_bt.interface import Command, Report, SiteSensors
from rex_bt.safety.faults import FaultSchedule
from rex_bt.sim.site import SimulatedSite


class SensedSite:
    """A `Ground`: the simulated site plus its monitoring sensors, read at the ground's clock."""

    def __init__(self, site: SimulatedSite, schedule: FaultSchedule) -> None:
        self.site = site
        self.schedule = schedule

    def send(self, command: Command) -> None:
        """Start executing `command`."""
        self.site.send(command)

    def advance(self, dt_s: float) -> None:
        """Let time pass at the site."""
        self.site.advance(dt_s)

    def poll(self) -> Report | None:
        """Return the finished command's report, once."""
        return self.site.poll()

    def halt(self) -> None:
        """Stop the command under way where it is."""
        self.site.halt()

    def sensors(self) -> SiteSensors:
        """Read the gas detector, the perimeter sensor and the tools' self-tests now."""
        now = self.site.now_s
        gas = self.site.gas_ppm(now)
        return SiteSensors(gas, self.schedule.person_in_zone(now), self.schedule.tool_faults(now))
