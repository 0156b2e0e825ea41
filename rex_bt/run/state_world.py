"""A saved run's world written back as a world file, so the world loader checks it again.

A state file carries its `Scenario` as data; a crafted or damaged file can hold values no world
file could (a NaN rate, a 1e-9 m soil cell, a NaN fault time). Rather than a second copy of the
loader's ranges, the scenario is written as the YAML document the loader reads (every length as
`"<repr> m"`, every duration, rate, speed and angle with its unit, so each float reads back to the
same bits) and loaded with `load_scenario_text`: it then meets every check a world file meets,
and the scenario the loader builds must equal the saved one.
"""

from __future__ import annotations

from typing import Any

from rex_bt.world.geometry import Cuboid, cuboid_to_two_point
from rex_bt.world.scenario_types import (
    BuriedObject,
    ExcavatorSpec,
    Fault,
    GroundPhysics,
    MapRecord,
    Scenario,
    Tools,
)


def _m(value: object) -> object:
    """A length as the loader reads it: `<repr> m` (a value that is no float stays as it is)."""
    return _unit(value, "m")


def _unit(value: object, unit: str) -> object:
    return f"{value!r} {unit}" if isinstance(value, float | int) and not isinstance(
        value, bool) else value


def _geometry(bounds: Cuboid) -> dict[str, object]:
    """A cuboid as `faces:` (depth positive down: the loader's z = -depth is exact).

    `faces:` depths are never negative, so an object standing above the ground (only a
    `two_point:` can say so) is written as one: its faces then come back within float rounding.
    """
    (x0, y0, z0), (x1, y1, z1) = bounds.lo, bounds.hi
    if z1 > 0.0 and max(x1 - x0, y1 - y0) > 0.0:
        tp = cuboid_to_two_point(bounds)
        return {"two_point": {"from": [_m(tp.start[0]), _m(tp.start[1]), _m(-tp.start[2])],
                              "to": [_m(tp.end[0]), _m(tp.end[1]), _m(-tp.end[2])],
                              "section": [_m(tp.section_m[0]), _m(tp.section_m[1])]}}
    return {"faces": {"min_x": _m(x0), "max_x": _m(x1), "min_y": _m(y0), "max_y": _m(y1),
                      "min_depth": _m(-z1), "max_depth": _m(-z0)}}


def _excavator(spec: ExcavatorSpec) -> dict[str, object]:
    return {"kind": spec.kind, "reach": [_m(spec.reach_x_m), _m(spec.reach_y_m),
                                         _m(spec.reach_z_m)],
            "rate": _unit(spec.rate_m3_s, "m3/s"), "tolerance": _m(spec.tolerance_m)}


def _tools(tools: Tools) -> dict[str, object]:
    scanner = tools.scanner
    return {
        "scanner": {
            "sensors": [{"kind": s.kind, "max_range": _m(s.max_range_m),
                         "accuracy": _m(s.accuracy_m), "min_size_at_1m": _m(s.min_size_at_1m_m)}
                        for s in scanner.sensors],
            "head": [_m(scanner.head_x_m), _m(scanner.head_y_m)],
            "standoff": _m(scanner.standoff_m),
            "sweep_speed": _unit(scanner.sweep_speed_m_s, "m/s"),
        },
        **{name: _excavator(spec) for name, spec in tools.excavators().items()},
        "tool_change": _unit(tools.tool_change_s, "s"),
    }


def _object(obj: BuriedObject) -> dict[str, object]:
    out: dict[str, object] = {"name": obj.name, "role": obj.role, "material": obj.material,
                              "carries_gas": obj.carries_gas, **_geometry(obj.bounds)}
    if obj.tracer_wire:
        out["tracer_wire"] = True
    if obj.preplanned:
        dx, dy, dz = obj.map_offset_m
        out["map"] = {"uncertainty": _m(obj.map_uncertainty_m),
                      "offset": [_m(dx), _m(dy), _m(-dz)]}
    return out


def _fault(fault: Fault) -> object:
    """A fault as a world file writes it: `kind@T s[-T s][:detail]`."""
    text = f"{fault.kind}@{fault.at_s!r} s"
    if fault.until_s is not None:
        text += f"-{fault.until_s!r} s"
    return f"{text}:{fault.detail}" if fault.detail else text


def _map_only(record: MapRecord) -> dict[str, object]:
    return {"name": record.name, "material": record.material,
            "uncertainty": _m(record.uncertainty_m), **_geometry(record.bounds)}


def _ground(physics: GroundPhysics) -> dict[str, object]:
    out: dict[str, object] = {
        "sensing": physics.sensing,
        "radar_attenuation_db_per_m": physics.radar_attenuation_db_per_m,
        "clutter_per_m2": physics.clutter_per_m2, "error_dof": physics.error_dof,
        "bias": physics.bias}
    if physics.locator is not None:  # issue 28: its errors, as the world file states them [%]
        out["locator"] = {"depth_error_pct": 100.0 * physics.locator.depth_error_frac,
                          "position_error_pct": 100.0 * physics.locator.position_error_frac}
    return out


def scenario_document(scenario: Scenario) -> dict[str, Any]:
    """`scenario` as the YAML document `load_scenario_text` reads (SI units, written out).

    Args:
        scenario: the world to write out.

    Returns:
        A YAML-ready document, in SI units.
    """
    doc: dict[str, Any] = {"name": scenario.name}
    if scenario.length_unit is not None:
        doc["units"] = scenario.length_unit
    site = scenario.site
    doc["site"] = {"length_x": _m(site.length_x_m), "width_y": _m(site.width_y_m),
                   "depth": _m(site.depth_m)}
    doc["soil_resolution"] = _m(scenario.soil_resolution_m)
    doc["tools"] = _tools(scenario.tools)
    truck = scenario.truck
    doc["truck"] = {"x": _m(truck.x_m), "y": _m(truck.y_m), "yaw": _unit(truck.yaw_rad, "rad")}
    if truck.movable:  # issue 24: where it may park, and a move's cost
        doc["truck"].update(
            movable=True, move_time=_unit(truck.move_time_s, "s"),
            region=[{"x": [_m(r[0]), _m(r[1])], "y": [_m(r[2]), _m(r[3])]}
                    for r in truck.park_regions])
    doc["objects"] = [_object(o) for o in scenario.objects]
    if scenario.faults:
        doc["faults"] = [_fault(f) for f in scenario.faults]
    if scenario.map_only:
        doc["map_only"] = [_map_only(r) for r in scenario.map_only]
    doc["ground"] = _ground(scenario.physics)
    return doc
