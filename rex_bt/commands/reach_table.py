"""The work of `rex reach`: load the arm, solve the table per tool and heading, print it."""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Sequence
from typing import Any

from rex_bt.commands.reach_grid import Bar, check_grid
from rex_bt.errors import printable
from rex_bt.world.units import format_length
from robot.clearance import Box
from robot.errors import RobotError
from robot.model import HEADINGS, RexArm, TruckPlacement
from robot.reach import ReachShare, reach_share


def _as_dict(r: ReachShare) -> dict[str, Any]:
    return {"tool": r.tool, "heading": r.heading, "share": r.share, "cells": r.cells,
            "missed_bands": [{"z_lo_m": b.z_lo_m, "z_hi_m": b.z_hi_m,
                              "depth_top_m": depth_m(b.z_hi_m),
                              "depth_bottom_m": depth_m(b.z_lo_m), "share": b.share,
                              "missed_lo": b.missed_bounds.lo if b.missed_bounds else None,
                              "missed_hi": b.missed_bounds.hi if b.missed_bounds else None}
                             for b in r.missed_bands]}


def _table(arm: RexArm, box: Box, resolution_m: float, tools: Sequence[str]) -> list[ReachShare]:
    """Every tool the truck carries and heading (the scanner only looks down), with progress."""
    jobs = [(tool, heading) for tool in tools
            for heading in (HEADINGS if tool != "scanner" else ("down",))]
    sizes = [hi - lo for lo, hi in zip(box.lo, box.hi, strict=True)]
    cells = math.prod(max(1, round(s / resolution_m)) for s in sizes)
    bar = Bar(cells * len(jobs))
    out = []
    try:
        for k, (tool, heading) in enumerate(jobs):
            bar.job(k, len(jobs), f"{tool} {heading}")
            out.append(reach_share(arm, box, tool, heading, resolution_m, on_row=bar.row))
    finally:
        bar.close()
    return out


def run(args: argparse.Namespace) -> int:
    """Load the world, place the truck, print the reach table; 0 on success, 2 on our errors."""
    from rex_bt.world.scenario import load_scenario
    from rex_bt.world.shipped import world_file

    scenario = load_scenario(world_file(args.world))
    site = scenario.site
    box = Box((0.0, 0.0, -site.depth_m), (site.length_x_m, site.width_y_m, 0.0), "site")
    check_grid(box, args.resolution)
    truck = scenario.truck
    try:
        arm = RexArm.load(TruckPlacement(truck.x_m, truck.y_m, truck.yaw_rad))
        tools = ("scanner", *scenario.tools.excavators())  # the world's, not every registered
        table = _table(arm, box, args.resolution, tools)
    except RobotError as err:
        print(f"rex: {printable(' '.join(str(err).split()))}", file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps({"world": scenario.name, "resolution_m": args.resolution,
                          "truck": [truck.x_m, truck.y_m, truck.yaw_rad],
                          "reach": [_as_dict(r) for r in table]}, indent=2))
        return 0
    unit = scenario.length_unit

    def length(v: float) -> str:
        return format_length(v, unit)

    print(f"reach over {scenario.name}: {length(site.length_x_m)} x {length(site.width_y_m)} x "
          f"{length(site.depth_m)} deep, truck at ({length(truck.x_m)}, {length(truck.y_m)}), "
          f"grid {length(args.resolution)}")
    for r in table:
        print(f"  {r.tool:<9} {r.heading:<5} {100 * r.share:6.1f} %{missed_text(r, unit)}")
    return 0


def depth_m(z_m: float) -> float:
    """The depth below the surface [m] of a site-frame z (z up, 0 at the surface).

    Never negative; a float's residue at the surface (-7.1e-15 m) is the surface itself.
    """
    return max(0.0, round(-z_m, 9))


def missed_text(r: ReachShare, unit: str | None) -> str:
    """`  missed in 2 depth bands, at depths 3 ft 9 in..5 ft` (depth positive down), or ''."""
    missed = r.missed_bands
    if not missed:
        return ""
    top = depth_m(max(b.z_hi_m for b in missed))
    bottom = depth_m(min(b.z_lo_m for b in missed))
    return (f"  missed in {len(missed)} depth bands, at depths "
            f"{format_length(top, unit)}..{format_length(bottom, unit)}")
