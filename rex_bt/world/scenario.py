"""World files (YAML) -> a validated `Scenario` (the paper's simulator model, section 2.4.3).

Schema (see worlds/paper_example.yaml): `units` (file-wide unit for bare lengths), `name`, `site`,
`soil_resolution`, `tools` (`rex_bt.world.scenario_tools`), `truck`, `objects`
(two-point or face geometry, depth positive down), `faults`, and the map and ground physics of
`rex_bt.world.scenario_map` (`map:` offsets, `map_only:` records, `ground:`). Everything but `site`
and `objects` has a documented default below. Any malformed file raises one `WorldFileError`.
"""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Any, get_args

from rex_bt.errors import GeometryError
from rex_bt.world.geometry import AXES, Cuboid, TwoPoint, two_point_to_cuboid
from rex_bt.world.input_limits import (
    MAX_SITE_M,
    check_elements,
    check_length_at_most,
    check_near_site,
    check_soil_grid,
    check_truck,
    check_truck_near,
)
from rex_bt.world.scenario_map import check_map_only, ground_physics, map_only_record, object_map
from rex_bt.world.scenario_tools import (  # DEFAULT_SENSORS: the sensors' defaults, read by tests
    DEFAULT_SENSORS,
    SENSOR_KINDS,
    TOOLS_KEYS,
    parse_tools,
)
from rex_bt.world.scenario_types import (
    BuriedObject,
    Fault,
    Material,
    Role,
    Scenario,
    Site,
    Tools,
    Truck,
)
from rex_bt.world.schema_check import (
    Doc,
    Section,
    check_positive,
    convert_value,
    read_world_text,
    vector,
)
from rex_bt.world.truck_park import TRUCK_KEYS, parse_park
from rex_bt.world.units import (
    IN_M,
    LENGTH_UNITS_M,
    format_length,
    parse_angle,
    parse_duration,
)
from robot.tools.registry import EXCAVATORS, TOOLS

MATERIALS: tuple[str, ...] = get_args(Material)
ROLES: tuple[str, ...] = get_args(Role)
# the site's faults, then each tool's (robot.tools.registry): the excavators', the scanner's
TOOL_FAULT_KINDS: tuple[str, ...] = (*(TOOLS[n].fault_kind for n in EXCAVATORS),
                                     TOOLS["scanner"].fault_kind)
FAULT_KINDS = ("stop", "person", "gas", *TOOL_FAULT_KINDS)
# What each fault kind takes besides its start: an end time (`-T`, while it lasts) and a detail
# (`:X`); a part a kind does not take is refused rather than ignored.
FAULT_TAKES: dict[str, tuple[bool, str | None]] = {
    "stop": (False, None),  # one press of Stop
    "person": (True, None),  # someone in the danger zone from T1 to T2 (the end is required)
    "gas": (False, "ppm"),  # a leak; :LEVEL its peak reading [ppm] (default GAS_PEAK_PPM)
    **{kind: (True, None) for kind in TOOL_FAULT_KINDS},  # a tool fails from T1 (to T2)
    "scanner_fault": (True, "sensor"),  # :SENSOR one sensor, else the whole scanner
}
# Kinds whose end time is required: a person who never leaves would hold the run at its guard
# until the tick limit, so the file must say when they leave (issue 22).
FAULT_NEEDS_END = frozenset({"person"})
# The longest a person may stay in the zone: what a run waits out inside its tick limit (it
# waits tick by tick, 5 s a tick: 180,000 of the 200,000 ticks of run.config, the rest left for
# the work), so that it never halts on that limit without naming them.
MAX_PERSON_STAY_S = 900_000.0
MAX_GAS_PPM = 1e6  # all gas
_GAS_NUMBER = re.compile(r"^(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][-+]?[0-9]+)?$")

DEFAULT_TRUCK_X_M = -0.9
DEFAULT_SOIL_RESOLUTION_M = IN_M
_FAULT = re.compile(r"^(?P<kind>[a-z_]+)@(?P<at>[^-:]+)(?:-(?P<until>[^:]+))?(?::(?P<detail>.+))?$")

__all__ = ["DEFAULT_SENSORS", "SENSOR_KINDS", "load_scenario", "load_scenario_text"]


def load_scenario(path: str | Path) -> Scenario:
    """Load and validate the world file at `path`; raise WorldFileError on anything malformed."""
    return load_scenario_text(read_world_text(path), str(path))


def load_scenario_text(text: str, source: str = "<text>") -> Scenario:
    """Load and validate world-file text; `source` names it in errors."""
    doc = Doc(text, source)
    top = Section.of(
        doc, "", doc.data, ("site", "objects"),
        ("name", "units", "soil_resolution", "tools", "truck", "faults", "description",
         "map_only", "ground", "danger_zone"),
    )
    if top.has("units"):
        doc.default_unit = top.string("units", tuple(LENGTH_UNITS_M))
    if top.has("description"):
        top.string("description")
    name = top.string("name") if top.has("name") else Path(source).stem or "world"
    site = _site(top.section("site", ("length_x", "width_y", "depth"), ()))
    resolution = top.length("soil_resolution", DEFAULT_SOIL_RESOLUTION_M)
    if resolution > min(site.length_x_m, site.width_y_m, site.depth_m):
        raise doc.error("soil_resolution", "a cell no larger than the site",
                        format_length(resolution, doc.default_unit))
    check_soil_grid(doc, site, resolution)
    tools = parse_tools(top.section("tools", (), TOOLS_KEYS))
    check_elements(doc, site, tools)
    truck_sec = top.section("truck", (), TRUCK_KEYS)
    truck = parse_park(truck_sec, site, _truck(truck_sec, site))
    check_truck_near(doc, site, truck)
    check_truck(doc, site, tools, truck)
    objects = tuple(_object(doc, path, v) for path, v in top.items("objects", min_items=1))
    _check_objects(doc, objects, site)
    faults = tuple(_fault(doc, p, v, tools) for p, v in top.items("faults")) if top.has(
        "faults"
    ) else ()
    map_only = tuple(
        map_only_record(doc, p, v, MATERIALS, _geometry) for p, v in top.items("map_only")
    ) if top.has("map_only") else ()
    check_map_only(doc, map_only, [o.name for o in objects], site)
    physics = ground_physics(top, site)
    target = next(o for o in objects if o.role == "target")
    if physics.locator is not None and not target.conductive:
        raise doc.error("ground.locator", "a target a locator's signal can be put on (metal, a "
                        "cable, or a plastic line with tracer_wire: true)",
                        f"'{target.name}', {target.material.replace('_', ' ')} with no tracer "
                        "wire")
    zone = top.section("danger_zone", (), ("margin",))  # absent: {} (the default margin)
    margin = check_length_at_most(
        doc, "danger_zone.margin", zone.length("margin", DANGER_ZONE_MARGIN_M, positive=False),
        MAX_SITE_M, "a danger zone margin")
    return Scenario(name, source, site, tools, truck, objects, faults, resolution,
                    doc.default_unit, map_only, physics, margin)


DANGER_ZONE_MARGIN_M = 2.0  # a person this near the site's edge is in the arm's reach [m]


def _site(sec: Section) -> Site:
    sizes = [check_length_at_most(sec.doc, sec.sub_path(key), sec.length(key), MAX_SITE_M,
                                  "a site side") for key in ("length_x", "width_y", "depth")]
    return Site(*sizes)


def _truck(sec: Section, site: Site) -> Truck:
    x = sec.convert("x", sec.doc_length, DEFAULT_TRUCK_X_M)
    y = sec.convert("y", sec.doc_length, site.width_y_m / 2)
    yaw = sec.convert("yaw", parse_angle, 0.0)
    if 0.0 < x < site.length_x_m and 0.0 < y < site.width_y_m:
        raise sec.doc.error(
            sec.path, "the truck parked outside the site footprint (x <= 0 or x >= "
            f"{site.length_x_m:g} m, or y <= 0 or y >= {site.width_y_m:g} m)",
            f"x = {x:g} m, y = {y:g} m, inside the site",
        )
    return Truck(x, y, math.remainder(yaw, 2 * math.pi))


def _object(doc: Doc, path: str, value: object) -> BuriedObject:
    sec = Section.of(
        doc, path, value, ("name", "role", "material"),
        ("carries_gas", "two_point", "faces", "map", "description", "tracer_wire"),
    )
    name = sec.string("name")
    role = sec.string("role", ROLES)
    material = sec.string("material", MATERIALS)
    bounds = _geometry(sec)
    preplanned, uncertainty, offset = object_map(sec)
    return BuriedObject(
        name, role, material, bounds, preplanned, uncertainty,  # type: ignore[arg-type]
        sec.boolean("carries_gas", False), offset, sec.boolean("tracer_wire", False),
    )


def _geometry(sec: Section) -> Cuboid:
    """Exactly one of `two_point` or `faces`."""
    if sec.has("two_point") == sec.has("faces"):
        found = "both" if sec.has("faces") else "neither"
        raise sec.doc.error(sec.path, "exactly one of two_point or faces", found)
    return _two_point(sec) if sec.has("two_point") else _faces(sec)


def _two_point(obj: Section) -> Cuboid:
    sec = obj.section("two_point", ("from", "to", "section"), ())
    doc = sec.doc
    start = vector(doc, sec.sub_path("from"), sec.raw("from"), 3, sec.doc_length)
    end = vector(doc, sec.sub_path("to"), sec.raw("to"), 3, sec.doc_length)
    section = vector(doc, sec.sub_path("section"), sec.raw("section"), 2, sec.doc_length)
    for i, size in enumerate(section):
        check_positive(doc, f"{sec.sub_path('section')}[{i}]", size)
    differing = [AXES[i] for i in range(3) if abs(start[i] - end[i]) > 1e-9]
    if len(differing) != 1:
        raise doc.error(
            sec.sub_path("to"),
            "a point differing from 'from' along exactly one axis (x, y or depth)",
            f"{len(differing)} differing axes",
        )
    try:  # depth is positive down in the file; z = -depth in the site frame
        tp = TwoPoint(
            (start[0], start[1], -start[2]), (end[0], end[1], -end[2]),
            (section[0], section[1]),
        )
        return two_point_to_cuboid(tp)
    except GeometryError as err:  # pragma: no cover - the checks above make this unreachable
        raise doc.error(sec.path, "a valid two-point object", str(err)) from None


def _faces(obj: Section) -> Cuboid:
    keys = ("min_x", "max_x", "min_y", "max_y", "min_depth", "max_depth")
    sec = obj.section("faces", keys, ())
    v = {k: sec.length(k, positive=False) if "depth" in k else sec.convert(k, sec.doc_length)
         for k in keys}
    for axis in ("x", "y", "depth"):
        if v[f"max_{axis}"] <= v[f"min_{axis}"]:
            raise sec.doc.error(
                sec.sub_path(f"max_{axis}"), f"max_{axis} greater than min_{axis}",
                f"{v[f'max_{axis}']:g} m <= {v[f'min_{axis}']:g} m (zero or negative size)",
            )
    return Cuboid.from_bounds(
        v["min_x"], v["max_x"], v["min_y"], v["max_y"], -v["max_depth"], -v["min_depth"]
    )


def _check_objects(doc: Doc, objects: tuple[BuriedObject, ...], site: Site) -> None:
    targets = [i for i, o in enumerate(objects) if o.role == "target"]
    if len(targets) != 1:
        names = ", ".join(f"objects[{i}] '{objects[i].name}'" for i in targets) or "none"
        field = f"objects[{targets[1]}].role" if len(targets) > 1 else "objects"
        raise doc.error(field, "exactly one object with role: target", f"{len(targets)} ({names})")
    seen: dict[str, int] = {}
    for i, obj in enumerate(objects):
        if obj.name in seen:
            raise doc.error(
                f"objects[{i}].name", "a unique object name",
                f"'{obj.name}', already used by objects[{seen[obj.name]}]",
            )
        seen[obj.name] = i
        if not obj.bounds.overlaps(site.bounds):
            raise doc.error(
                f"objects[{i}]", "an object at least partly inside the site",
                f"'{obj.name}' wholly outside it",
            )
        check_near_site(doc, f"objects[{i}]", obj.bounds, site)
        for j in range(i):
            common = obj.bounds.intersection(objects[j].bounds)
            if common is not None:
                raise doc.error(
                    f"objects[{i}]", "objects that do not overlap",
                    f"'{obj.name}' overlapping objects[{j}] '{objects[j].name}' by "
                    f"{common.volume:.3g} m3",
                )


def _fault(doc: Doc, path: str, value: object, tools: Tools) -> Fault:
    expected = "a fault like 'stop@300s', 'person@120s-180s' or 'scanner_fault@0s:magnetometer'"
    match = _FAULT.match(value.strip()) if isinstance(value, str) else None
    if match is None:
        raise doc.error(path, expected, repr(value)[:80])
    kind = match["kind"]
    if kind not in FAULT_KINDS:
        raise doc.error(path, f"a fault kind among {', '.join(FAULT_KINDS)}", repr(kind))
    takes_until, takes_detail = FAULT_TAKES[kind]
    if match["until"] is not None and not takes_until:
        raise doc.error(path, f"'{kind}@T' without an end time (a {kind} fault takes none)",
                        repr(value))
    if match["detail"] is not None and takes_detail is None:
        raise doc.error(path, f"'{kind}@T' without ':...' (a {kind} fault takes no detail)",
                        repr(value))
    if match["until"] is None and kind in FAULT_NEEDS_END:
        raise doc.error(path, f"'{kind}@T1-T2' with the time they leave (someone who never "
                        "leaves the danger zone would hold the run at a halt)", repr(value))
    at_s = convert_value(doc, path, match["at"].strip(), parse_duration)
    until_s: Any = None
    if match["until"] is not None:
        until_s = convert_value(doc, path, match["until"].strip(), parse_duration)
        if until_s <= at_s:
            raise doc.error(path, "an end time after the start time", repr(value))
        if kind in FAULT_NEEDS_END and until_s - at_s > MAX_PERSON_STAY_S:
            raise doc.error(path, f"a stay in the danger zone of at most {MAX_PERSON_STAY_S:g} s "
                            "(what a run waits out within its tick limit)", repr(value))
    if at_s < 0:
        raise doc.error(path, "a time of zero or more", repr(value))
    detail = (match["detail"] or "").strip()
    if match["detail"] is not None and not detail:
        raise doc.error(path, f"a {takes_detail} after ':'", repr(value))
    if takes_detail == "ppm" and detail:
        detail = _gas_level(doc, path, detail)
    if kind == "scanner_fault" and detail:
        kinds = tuple(s.kind for s in tools.scanner.sensors)
        if detail not in kinds:
            raise doc.error(path, f"a sensor among {', '.join(kinds)}", repr(detail))
    return Fault(kind, at_s, until_s, detail)



def _gas_level(doc: Doc, path: str, text: str) -> str:
    """Check a gas fault's level (`99999` or `500 ppm`) and return it as the number alone."""
    number = text.removesuffix("ppm").strip()
    ppm = float(number) if _GAS_NUMBER.match(number) else math.nan  # ASCII digits only
    if not (math.isfinite(ppm) and 0 < ppm <= MAX_GAS_PPM):
        raise doc.error(path, f"a gas level above 0 and at most {MAX_GAS_PPM:.0f} ppm",
                        repr(text))
    return f"{ppm:g}"
