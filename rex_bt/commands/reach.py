"""`rex reach WORLD`: the share of the site each tool can work from the truck, per heading."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from robot.clearance import Box
from robot.errors import RobotError
from robot.model import RexArm, TruckPlacement
from robot.reach import ReachShare, reach_table


def register(subparsers: Any) -> None:
    """Add the `reach` subcommand."""
    p = subparsers.add_parser("reach", help="kinematic reach of each tool over the site")
    p.add_argument("world", help="world file (YAML)")
    p.add_argument("--json", action="store_true", help="print JSON instead of a table")
    p.add_argument("--resolution", type=float, default=0.1, metavar="M",
                   help="grid spacing [m] (default 0.1)")
    p.set_defaults(func=run)


def _as_dict(r: ReachShare) -> dict[str, Any]:
    return {"tool": r.tool, "heading": r.heading, "share": r.share, "cells": r.cells,
            "missed_bands": [{"z_lo_m": b.z_lo_m, "z_hi_m": b.z_hi_m, "share": b.share,
                              "missed_lo": b.missed_bounds.lo if b.missed_bounds else None,
                              "missed_hi": b.missed_bounds.hi if b.missed_bounds else None}
                             for b in r.missed_bands]}


def run(args: argparse.Namespace) -> int:
    """Load the world, place the truck, print the reach table; 0 on success, 2 on our errors."""
    from rex_bt.scenario import load_scenario

    scenario = load_scenario(args.world)
    if args.resolution <= 0:
        print(f"rex: --resolution must be positive, got {args.resolution}", file=sys.stderr)
        return 2
    site = scenario.site
    box = Box((0.0, 0.0, -site.depth_m), (site.length_x_m, site.width_y_m, 0.0), "site")
    truck = scenario.truck
    try:
        arm = RexArm.load(TruckPlacement(truck.x_m, truck.y_m, truck.yaw_rad))
        table = reach_table(arm, box, args.resolution)
    except RobotError as err:
        print(f"rex: {err}", file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps({"world": scenario.name, "resolution_m": args.resolution,
                          "truck": [truck.x_m, truck.y_m, truck.yaw_rad],
                          "reach": [_as_dict(r) for r in table]}, indent=2))
        return 0
    print(f"reach over {scenario.name}: {site.length_x_m:.3f} x {site.width_y_m:.3f} x "
          f"{site.depth_m:.3f} m, truck at ({truck.x_m:.3f}, {truck.y_m:.3f}) m, "
          f"grid {args.resolution:g} m")
    for r in table:
        missed = r.missed_bands
        where = "" if not missed else (
            f"  missed in {len(missed)} depth bands, worst z {min(b.z_lo_m for b in missed):.2f}"
            f"..{max(b.z_hi_m for b in missed):.2f} m")
        print(f"  {r.tool:<9} {r.heading:<5} {100 * r.share:6.1f} %{where}")
    return 0
