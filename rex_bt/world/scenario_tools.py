"""A world file's `tools:` section -> `Tools`: the scanner, its sensors and the excavators.

The excavators, their keys and their defaults come from the tool registry
(`robot.tools.registry`): every truck carries the fitted ones; an optional one (`fitted=False`)
only where the world names it, e.g. `tools: {vacuum: {}}` (its registry defaults).
"""

from __future__ import annotations

from rex_bt.world.input_limits import (
    MAX_ELEMENT_M,
    MAX_TOOL_CHANGE_S,
    RATE_RANGE_M3_S,
    SWEEP_SPEED_RANGE_M_S,
    check_length_at_most,
    check_range,
)
from rex_bt.world.scenario_types import ExcavatorSpec, ScannerSpec, SensorSpec, Tools
from rex_bt.world.schema_check import Section, check_positive, vector
from rex_bt.world.sensor_registry import SENSORS
from rex_bt.world.units import parse_duration, parse_rate, parse_speed
from robot.tools.registry import EXCAVATORS, TOOLS

SENSOR_KINDS: tuple[str, ...] = tuple(SENSORS)
TOOLS_KEYS: tuple[str, ...] = ("scanner", *EXCAVATORS, "tool_change")  # what `tools:` may hold

# each kind's data-sheet defaults (the sensor registry's, tuned to the paper's section 3.3)
DEFAULT_SENSORS: dict[str, SensorSpec] = {
    k: SensorSpec(s.kind, s.max_range_m, s.accuracy_m, s.min_size_at_1m_m)
    for k, s in SENSORS.items()}
DEFAULT_SCANNER_HEAD_M = (0.6, 0.6)  # array footprint, about 2 ft x 2 ft
DEFAULT_STANDOFF_M = 0.1
DEFAULT_SWEEP_SPEED_M_S = 0.1
DEFAULT_TOOL_CHANGE_S = 90.0


def default_excavator(name: str) -> ExcavatorSpec:
    """The registry's defaults for the excavating tool `name`, as a world file's spec."""
    d = TOOLS[name].excavator
    assert d is not None, f"{name} is no excavating tool"
    return ExcavatorSpec(d.kind, *d.reach_m, d.rate_m3_s, d.tolerance_m)


def parse_tools(sec: Section) -> Tools:
    """The world file's `tools:` section; an optional excavator is fitted only if named.

    Primary: auger, 1 ft x 1 ft x 6 in element, 6 in tolerance, ~0.003 m3/s (6.4 ft3/min): the
    REX field goal of 3 x 4 x 4 ft in 30 min needs ~0.0008 m3/s overall. Secondary: air knife,
    4 in. Others: their registry rows (`robot.tools.registry`).
    """
    scanner = _scanner(sec.section("scanner", (), ("sensors", "head", "standoff", "sweep_speed",
                                                   "may_miss")))
    primary = _excavator(sec, "primary", default_excavator("primary"))
    secondary = _excavator(sec, "secondary", default_excavator("secondary"))
    more = tuple((name, _excavator(sec, name, default_excavator(name))) for name in EXCAVATORS
                 if not TOOLS[name].fitted and sec.has(name))
    change = sec.convert("tool_change", parse_duration, DEFAULT_TOOL_CHANGE_S)
    check_positive(sec.doc, sec.sub_path("tool_change"), change, positive=False, kind="duration")
    check_range(sec.doc, sec.sub_path("tool_change"), change, 0.0, MAX_TOOL_CHANGE_S, "s")
    return Tools(scanner, primary, secondary, change, more)


def _scanner(sec: Section) -> ScannerSpec:
    doc = sec.doc
    if sec.has("sensors"):
        sensors: list[SensorSpec] = []
        for path, value in sec.items("sensors", min_items=1):
            sensors.append(_sensor(Section.of(
                doc, path, value, ("kind",), ("max_range", "accuracy", "min_size_at_1m")
            )))
            kinds = [s.kind for s in sensors]
            if len(set(kinds)) < len(kinds):
                raise doc.error(f"{path}.kind", "each sensor kind once", f"a second {kinds[-1]}")
    else:
        sensors = list(DEFAULT_SENSORS.values())
    head = DEFAULT_SCANNER_HEAD_M
    if sec.has("head"):
        hx, hy = vector(doc, sec.sub_path("head"), sec.raw("head"), 2, sec.doc_length)
        head = (check_positive(doc, sec.sub_path("head"), hx),
                check_positive(doc, sec.sub_path("head"), hy))
    standoff = sec.length("standoff", DEFAULT_STANDOFF_M, positive=False)
    speed = sec.convert("sweep_speed", parse_speed, DEFAULT_SWEEP_SPEED_M_S)
    check_positive(doc, sec.sub_path("sweep_speed"), speed, kind="speed")
    check_range(doc, sec.sub_path("sweep_speed"), speed, *SWEEP_SPEED_RANGE_M_S, "m/s")
    may_miss = sec.boolean("may_miss", False) if sec.has("may_miss") else None
    return ScannerSpec(tuple(sensors), head[0], head[1], standoff, speed, may_miss)


def _sensor(sec: Section) -> SensorSpec:
    kind = sec.string("kind", SENSOR_KINDS)
    base = DEFAULT_SENSORS[kind]
    return SensorSpec(
        base.kind,
        sec.length("max_range", base.max_range_m),
        sec.length("accuracy", base.accuracy_m, positive=False),
        sec.length("min_size_at_1m", base.min_size_at_1m_m, positive=False),
    )


def _excavator(parent: Section, key: str, base: ExcavatorSpec) -> ExcavatorSpec:
    sec = parent.section(key, (), ("kind", "reach", "rate", "tolerance"))
    doc = sec.doc
    kind = sec.string("kind", default=base.kind)
    reach = (base.reach_x_m, base.reach_y_m, base.reach_z_m)
    if sec.has("reach"):
        values = vector(doc, sec.sub_path("reach"), sec.raw("reach"), 3, sec.doc_length)
        for i, v in enumerate(values):
            check_positive(doc, f"{sec.sub_path('reach')}[{i}]", v)
            check_length_at_most(doc, f"{sec.sub_path('reach')}[{i}]", v, MAX_ELEMENT_M,
                                 "an element side")
        reach = (values[0], values[1], values[2])
    rate = sec.convert("rate", parse_rate, base.rate_m3_s)
    check_positive(doc, sec.sub_path("rate"), rate, kind="rate")
    check_range(doc, sec.sub_path("rate"), rate, *RATE_RANGE_M3_S, "m3/s")
    tolerance = sec.length("tolerance", base.tolerance_m, positive=False)
    return ExcavatorSpec(kind, reach[0], reach[1], reach[2], rate, tolerance)
