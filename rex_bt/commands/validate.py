"""`rex validate WORLD`: load a world file and summarise it in the paper's units (ft, in)."""

from __future__ import annotations

import argparse
import math
from typing import TYPE_CHECKING, Any

from rex_bt.errors import printable
from rex_bt.world.geometry import AXES, principal_axis
from rex_bt.world.units import FT_M, format_ft_in

if TYPE_CHECKING:  # the loader (YAML, the schema) only when a world is read, not for `--help`
    from rex_bt.world.scenario_types import BuriedObject, ExcavatorSpec, GroundPhysics, Scenario


def register(subparsers: Any) -> None:
    """Add the `validate` subcommand."""
    parser = subparsers.add_parser(
        "validate", help="check a world file and summarise it",
        description="Check a world file (its schema, units and the input limits: soil grid, "
        "element count, truck placement, and the physical range of every ground, map and tool "
        "number) and summarise it in feet and inches. Exit status: 0 "
        "valid, 2 with one line naming the file, line, field and what was expected.",
    )
    parser.add_argument("world", help="a world YAML file, or a shipped world by name")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Load `args.world` (errors propagate as WorldFileError) and print its summary."""
    from rex_bt.world.scenario import load_scenario
    from rex_bt.world.shipped import world_file

    # a closed pipe is handled by rex_bt.cli
    print(summarise(load_scenario(world_file(args.world))))
    return 0


def _excavator(label: str, spec: ExcavatorSpec) -> str:
    reach = " x ".join(format_ft_in(v) for v in (spec.reach_x_m, spec.reach_y_m, spec.reach_z_m))
    rate_ft3_min = spec.rate_m3_s / FT_M**3 * 60.0
    return (
        f"  {label}: {spec.kind}, element {reach}, tolerance {format_ft_in(spec.tolerance_m)}, "
        f"rate {rate_ft3_min:.3g} ft3/min"
    )


def _object(obj: BuriedObject) -> str:
    b = obj.bounds
    axis = principal_axis(b)
    across = 1 - axis
    depth_axis = -b.center[2]
    if b.size[axis] >= 3.0 * max(b.size[across], b.size[2]):  # a pipe or cable
        size = f"{format_ft_in(b.size[across])} x {format_ft_in(b.size[2])}"
        where = f"along {AXES[axis]} at {AXES[across]} {format_ft_in(b.center[across])}"
    else:  # a block: give its extent and centre
        size = " x ".join(format_ft_in(v) for v in b.size)
        where = f"block at x {format_ft_in(b.center[0])}, y {format_ft_in(b.center[1])}"
    gas = ", carries gas" if obj.carries_gas else ""
    mapped = "not preplanned"
    if obj.preplanned:
        mapped = f"preplanned ± {format_ft_in(obj.map_uncertainty_m)}"
        if any(obj.map_offset_m):
            dx, dy, dz = obj.map_offset_m
            mapped += (f", but the map draws it off by x {format_ft_in(dx)}, y {format_ft_in(dy)}"
                       f", depth {format_ft_in(-dz)}")
    return (
        f"  {printable(obj.name)}: {obj.role}, {obj.material}{gas}, {size}, {where}, "
        f"depth {format_ft_in(depth_axis)} (top {format_ft_in(-b.hi[2])}), {mapped}"
    )


def _ground(p: GroundPhysics) -> str:
    return (f"ground: realistic sensing: radar attenuation {p.radar_attenuation_db_per_m:g} dB/m, "
            f"{p.clutter_per_m2:g} clutter echoes per m2, Student-t errors (dof "
            f"{p.error_dof:g}) with a per-object bias of {p.bias:g} sigma; sensors miss, "
            "report false alarms and may be wrong beyond the uncertainty they report")


def summarise(s: Scenario) -> str:
    """Return the multi-line summary `rex validate` prints."""
    site = s.site
    sensors = ", ".join(k.kind for k in s.tools.scanner.sensors)
    lines = [
        f"{printable(s.source)}: valid world '{printable(s.name)}'",
        f"site: {format_ft_in(site.length_x_m)} (x) x {format_ft_in(site.width_y_m)} (y) x "
        f"{format_ft_in(site.depth_m)} deep, soil grid {format_ft_in(s.soil_resolution_m)}",
        "tools:",
        f"  scanner: {sensors}",
        *(_excavator(name, spec) for name, spec in s.tools.excavators().items()),
        f"  tool change: {s.tools.tool_change_s:g} s",
        f"truck: x {format_ft_in(s.truck.x_m)}, y {format_ft_in(s.truck.y_m)}, "
        f"yaw {math.degrees(s.truck.yaw_rad):g} deg",
        f"objects ({len(s.objects)}):",
        *(_object(o) for o in s.objects),
    ]
    if s.map_only:
        lines.append(f"map-only records ({len(s.map_only)}): on the map, nothing in the ground")
        lines += [f"  {printable(r.name)}: {r.material}, top at depth "
                  f"{format_ft_in(-r.bounds.hi[2])}, "
                  f"± {format_ft_in(r.uncertainty_m)}" for r in s.map_only]
    if s.physics.sensing != "ideal":
        lines.append(_ground(s.physics))
    if s.physics.locator is not None:
        loc = s.physics.locator
        lines.append(f"locator: its signal on {s.target.name}; reads the line's position and "
                     f"depth to {100 * loc.position_error_frac:g} % and "
                     f"{100 * loc.depth_error_frac:g} % of its depth (one sigma)")
    if s.faults:
        lines.append("faults: " + ", ".join(f"{f.kind}@{f.at_s:g}s" for f in s.faults))
    return "\n".join(lines)
