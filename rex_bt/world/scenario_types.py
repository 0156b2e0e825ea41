"""The world file's schema as frozen dataclasses (SI units, site frame z-up).

`rex_bt.world.scenario` loads and validates YAML into these; every other module reads only these.
A `Scenario` is the whole file, truth included; it splits into the `SiteSpec` (what the
supervisor may know: site, tools, truck, faults and the `UtilityMap`) and the `GroundTruth` (the
true objects, held only by the simulated ground and the report's truth metrics).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

from rex_bt.world.geometry import Cuboid
from rex_bt.world.sensor_registry import SensorKind

Role = Literal["target", "obstruction"]
Material = Literal[
    "steel", "cast_iron", "plastic", "concrete", "rock", "cable", "clay_tile", "wood"
]
SensingModel = Literal["ideal", "realistic"]
FERROUS_MATERIALS: frozenset[str] = frozenset({"steel", "cast_iron"})
# what carries a locator's signal put on the line: metal, and a cable's conductors
CONDUCTIVE_MATERIALS: frozenset[str] = frozenset({"steel", "cast_iron", "cable"})


@dataclass(frozen=True)
class Site:
    """The excavation volume: x, y on the surface, soil from z = -depth_m up to z = 0."""

    length_x_m: float
    width_y_m: float
    depth_m: float

    @property
    def bounds(self) -> Cuboid:
        """The site as a cuboid in the site frame."""
        return Cuboid((0.0, 0.0, -self.depth_m), (self.length_x_m, self.width_y_m, 0.0))


@dataclass(frozen=True)
class SensorSpec:
    """One scanner sensor: what it sees and how well."""

    kind: SensorKind
    max_range_m: float  # deepest stand-off distance at which it still reports anything [m]
    accuracy_m: float  # one-sigma position error at 1 m range [m]; scales with range
    min_size_at_1m_m: float  # smallest cross-section seen at 1 m range [m]; grows with range


@dataclass(frozen=True)
class ScannerSpec:
    """The scanner head: a flat array swept at a stand-off above the soil."""

    sensors: tuple[SensorSpec, ...]
    head_x_m: float  # footprint of the array [m]
    head_y_m: float
    standoff_m: float  # height above the soil while sweeping [m]
    sweep_speed_m_s: float
    # the data sheet's word on misses in range (`scanner: {may_miss: ...}`); None: not stated,
    # then the world's `ground: sensing:` says (a realistic ground's sensors may miss)
    may_miss: bool | None = None


@dataclass(frozen=True)
class ExcavatorSpec:
    """An excavating tool's gross dimensions and rate (paper 2.4.1)."""

    kind: str  # "auger", "bucket_ladder", "air_knife", ...
    reach_x_m: float  # the element the tool works without moving the arm [m]
    reach_y_m: float
    reach_z_m: float
    rate_m3_s: float  # soil removal rate while cutting [m^3/s]
    tolerance_m: float  # closest this tool may be commanded to a known object [m]


@dataclass(frozen=True)
class Tools:
    """The tools on the truck and the time one tool change at the rack takes.

    Every truck carries the paper's three; `more` holds the registry's optional excavators
    (`robot.tools.registry`, `fitted=False`) that the world file's `tools:` names.
    """

    scanner: ScannerSpec
    primary: ExcavatorSpec
    secondary: ExcavatorSpec
    tool_change_s: float
    more: tuple[tuple[str, ExcavatorSpec], ...] = ()  # (tool name, spec), in registry order

    def excavators(self) -> dict[str, ExcavatorSpec]:
        """Every excavating tool on the truck by name: primary, secondary, then `more`."""
        return {"primary": self.primary, "secondary": self.secondary, **dict(self.more)}

    def excavator(self, name: str) -> ExcavatorSpec | None:
        """The excavating tool `name`, or None when the truck does not carry it."""
        return self.excavators().get(name)


@dataclass(frozen=True)
class Truck:
    """Where the truck parks: the arm's base frame in the site frame."""

    x_m: float
    y_m: float
    yaw_rad: float
    movable: bool = False  # the crew may re-park it when the arm cannot reach (issue 24)
    # where its base may park when movable: (x_lo, x_hi, y_lo, y_hi) rectangles [m]
    park_regions: tuple[tuple[float, float, float, float], ...] = ()
    move_time_s: float = 0.0  # what one move costs: stowed arm to working again [s]


@dataclass(frozen=True)
class BuriedObject:
    """One true buried object and what the utility map says of it."""

    name: str
    role: Role
    material: Material
    bounds: Cuboid  # true extent, face representation, site frame [m]
    preplanned: bool  # on the utility map
    map_uncertainty_m: float  # how far the map may be off, per face [m] (0 if not preplanned)
    carries_gas: bool = False
    map_offset_m: tuple[float, float, float] = (0.0, 0.0, 0.0)  # map minus truth, site frame [m]
    tracer_wire: bool = False  # a plastic line laid with a wire a locator's signal can ride

    @property
    def ferrous(self) -> bool:
        """True when a magnetometer can see it."""
        return self.material in FERROUS_MATERIALS

    @property
    def conductive(self) -> bool:
        """True when an electromagnetic locator's signal can be put on it."""
        return self.material in CONDUCTIVE_MATERIALS or self.tracer_wire


@dataclass(frozen=True)
class Fault:
    """An injected event at a simulated time (issue 6): `stop@300s`, `person@120s-180s` ..."""

    kind: str
    at_s: float
    until_s: float | None = None
    detail: str = ""


@dataclass(frozen=True)
class LocatorSpec:
    """An electromagnetic locator with its transmitter on the target line (issue 28).

    Its one-sigma errors are fractions of the line's depth below the receiver: 5 % for depth
    and position by default (Radiodetection's RD8200 reads depth to about 3 % where conditions
    suit, and warns that they often do not).
    """

    depth_error_frac: float = 0.05
    position_error_frac: float = 0.05


@dataclass(frozen=True)
class GroundPhysics:
    """How the simulated sensors behave in this ground: truth, never read by the supervisor.

    `ideal` is the original model (every object in range seen, noise clipped at 3 sigma, no false
    alarms); `realistic` uses the fields below (see `rex_bt.sim.realistic` and the README).
    """

    sensing: SensingModel = "ideal"
    radar_attenuation_db_per_m: float = 8.0  # one-way loss of the soil (moist loam; wet clay 30+)
    clutter_per_m2: float = 0.3  # rocks, roots and voids that echo, per m2 of site plan
    error_dof: float = 3.0  # Student-t degrees of freedom of each reading's face errors
    bias: float = 1.0  # per-object bias shared by all readings, in units of a reading's sigma
    locator: LocatorSpec | None = None  # a locator's signal on the target line (None: none)


@dataclass(frozen=True)
class MapRecord:
    """One utility-map record: where the map shows an object and how far it claims it may be off."""

    name: str
    role: Role
    material: Material
    bounds: Cuboid  # the mapped extent, site frame [m]
    uncertainty_m: float  # the map's stated accuracy, per face [m]
    carries_gas: bool = False  # what the work order says it carries


@dataclass(frozen=True)
class UtilityMap:
    """The records the supervisor starts from (paper 3.2.1: preplan), never the truth."""

    records: tuple[MapRecord, ...] = ()


@dataclass(frozen=True)
class SiteSpec:
    """What the world file lets the supervisor know: no true object is in here."""

    name: str
    source: str
    site: Site
    tools: Tools
    truck: Truck
    target_name: str  # the work order: which object to expose, by its name on the map
    utility_map: UtilityMap
    faults: tuple[Fault, ...] = field(default=())
    # the scanner's data sheet: it may miss what is in range (a realistic ground), or never does
    sensors_may_miss: bool = False
    locator: LocatorSpec | None = None  # the crew's locator on the target line, when there is one
    # the soil's radar loss as the site's survey states it (the world's `ground:` section) [dB/m]
    surveyed_attenuation_db_per_m: float = 8.0


@dataclass(frozen=True)
class GroundTruth:
    """What is really in the ground: for the simulated ground and the truth metrics only."""

    objects: tuple[BuriedObject, ...]
    soil_resolution_m: float
    physics: GroundPhysics = field(default_factory=GroundPhysics)


@dataclass(frozen=True)
class Scenario:
    """A whole world file, validated: the supervisor's `spec` and the `truth` together."""

    name: str
    source: str  # the file it came from
    site: Site
    tools: Tools
    truck: Truck
    objects: tuple[BuriedObject, ...]
    faults: tuple[Fault, ...] = field(default=())
    soil_resolution_m: float = 0.0254
    length_unit: str | None = None  # the file's `units:` (lengths are shown in it); None: ft/in
    map_only: tuple[MapRecord, ...] = ()  # records with nothing in the ground (phantoms)
    physics: GroundPhysics = field(default_factory=GroundPhysics)
    # the danger zone a `person` fault puts someone in: the site's footprint widened by this on
    # every side, from the surface up (the world's `danger_zone: {margin: ...}`) [m]
    danger_zone_margin_m: float = 2.0

    @property
    def danger_zone(self) -> Cuboid:
        """The danger zone as a box in the site frame (2.5 m high: a person standing in it)."""
        m, (x0, y0, _), (x1, y1, z1) = self.danger_zone_margin_m, self.site.bounds.lo, \
            self.site.bounds.hi
        return Cuboid((x0 - m, y0 - m, z1), (x1 + m, y1 + m, z1 + 2.5))

    @property
    def target(self) -> BuriedObject:
        """The one target object."""
        return next(o for o in self.objects if o.role == "target")

    @property
    def utility_map(self) -> UtilityMap:
        """The map as the file states it: mapped objects where it shows them, then map-only ones."""
        return UtilityMap(tuple(
            MapRecord(o.name, o.role, o.material, o.bounds.translated(o.map_offset_m),
                      o.map_uncertainty_m, o.carries_gas)
            for o in self.objects if o.preplanned
        ) + self.map_only)

    @property
    def sensors_may_miss(self) -> bool:
        """Whether the supervisor plans for sensors that miss: the data sheet, else the ground."""
        stated = self.tools.scanner.may_miss
        return self.physics.sensing == "realistic" if stated is None else stated

    @property
    def spec(self) -> SiteSpec:
        """The part of the file the supervisor may read."""
        return SiteSpec(self.name, self.source, self.site, self.tools, self.truck,
                        self.target.name, self.utility_map, self.faults,
                        self.sensors_may_miss, self.physics.locator,
                        self.physics.radar_attenuation_db_per_m)

    @property
    def truth(self) -> GroundTruth:
        """The part of the file only the ground and the truth metrics may read."""
        return GroundTruth(self.objects, self.soil_resolution_m, self.physics)
