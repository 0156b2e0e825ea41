"""What the world model holds: known objects, domains, the changes it reports, rejected views."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from rex_bt.interface import Heading, Observation
from rex_bt.vocabulary import ActivityName
from rex_bt.world.geometry import Cuboid

ObjectStatus = Literal["suspected", "detected", "exposed"]
DomainStatus = Literal["inactive", "active", "completed"]
STATUS_RANK = {"suspected": 0, "detected": 1, "exposed": 2}
LOCATE_SIGMAS = 3.0  # a line this many of the locator's sigmas off its reading is another line
MIN_REACH_M = 0.6096  # a record may be off by this much at least, whatever the rules search [m]
AS_MAPPED = " (as mapped)"  # suffix of a record's mapped position kept after a scan moved it


@dataclass(frozen=True)
class KnownObject:
    """An object as the supervisor believes it: best bounds, per-face uncertainty [m], status."""

    name: str
    role: Literal["target", "obstruction"]
    bounds: Cuboid
    uncertainty_m: float
    status: ObjectStatus
    source: str  # "map", a sensor kind, or "exposure"
    ferrous: bool | None = None
    seen: Observation | None = None  # the latest close view of it, once a tool uncovered it

    @property
    def envelope(self) -> Cuboid:
        """Where the object may be: bounds inflated by the uncertainty."""
        return self.bounds.inflated(self.uncertainty_m)

    def summary(self) -> dict[str, object]:
        """JSON-able description for events."""
        return {
            "name": self.name,
            "role": self.role,
            "status": self.status,
            "bounds": self.bounds.as_dict(),
            "uncertainty_m": round(self.uncertainty_m, 5),
        }


@dataclass(frozen=True)
class Domain:
    """A working (excavated) or operating (being worked) volume, named as the paper names them."""

    name: str  # e.g. "top slice", "origin corner"
    activity: ActivityName
    region: Cuboid
    heading: Heading
    status: DomainStatus
    rule: str


@dataclass(frozen=True)
class ModelChange:
    """One change to the world model, for the event stream."""

    change: str
    name: str
    detail: dict[str, object]


@dataclass(frozen=True)
class Rejected:
    """An uncovered object that is not the target: its name, the view and why not."""

    name: str
    seen: Observation
    confidence: float
    why: str
