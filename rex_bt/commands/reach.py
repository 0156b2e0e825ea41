"""`rex reach WORLD`: the share of the site each tool can work from the truck, per heading."""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from collections.abc import Sequence
from typing import Any

from rex_bt.commands.arg_types import positive
from rex_bt.errors import RexError, printable
from rex_bt.world.units import format_count, format_length
from robot.clearance import Box
from robot.errors import RobotError
from robot.model import HEADINGS, RexArm, TruckPlacement
from robot.reach import ReachShare, reach_share

MIN_RESOLUTION_M = 0.01  # below 1 cm the grid says nothing the arm's own accuracy does not
# Grid points per tool and heading. The closed form decides most in microseconds, but a grid
# lying along the reach boundary is IK at each point, ~4 ms when it fails: ~2 min at the limit.
MAX_REACH_CELLS = 30_000
PROGRESS_AFTER_S = 1.0  # say how far it got once a table takes longer than this


def register(subparsers: Any) -> None:
    """Add the `reach` subcommand."""
    p = subparsers.add_parser(
        "reach", help="kinematic reach of each tool over the site",
        description="For each tool and heading, the share of the site's grid points the arm "
        "reaches from the world's truck placement (the arm's closed-form reach, inverse "
        "kinematics where a point lies at its boundary). "
        f"Grids of more than {format_count(MAX_REACH_CELLS)} points per tool and heading are "
        "refused; progress goes to stderr.",
    )
    p.add_argument("world", help="world file (YAML), or a shipped world by name")
    p.add_argument("--json", action="store_true", help="print JSON instead of a table")
    p.add_argument("--resolution", type=positive(MIN_RESOLUTION_M, 10.0, "m"), default=0.1,
                   metavar="M", help=f"grid spacing [m] (default 0.1, at least "
                   f"{MIN_RESOLUTION_M:g})")
    p.set_defaults(func=run)


def _as_dict(r: ReachShare) -> dict[str, Any]:
    return {"tool": r.tool, "heading": r.heading, "share": r.share, "cells": r.cells,
            "missed_bands": [{"z_lo_m": b.z_lo_m, "z_hi_m": b.z_hi_m,
                              "depth_top_m": depth_m(b.z_hi_m),
                              "depth_bottom_m": depth_m(b.z_lo_m), "share": b.share,
                              "missed_lo": b.missed_bounds.lo if b.missed_bounds else None,
                              "missed_hi": b.missed_bounds.hi if b.missed_bounds else None}
                             for b in r.missed_bands]}


def check_grid(box: Box, resolution_m: float) -> None:
    """Refuse a grid of more than MAX_REACH_CELLS points, naming the finest resolution allowed."""
    sizes = [hi - lo for lo, hi in zip(box.lo, box.hi, strict=True)]
    cells = math.prod(max(1, round(s / resolution_m)) for s in sizes)
    if cells > MAX_REACH_CELLS:
        finest = (math.prod(sizes) / MAX_REACH_CELLS) ** (1 / 3)
        raise RexError(
            f"--resolution {resolution_m:g}: the grid would have {format_count(cells)} points per "
            f"tool and heading; the limit is {format_count(MAX_REACH_CELLS)}: use a resolution of "
            f"at least {math.ceil(finest * 1000) / 1000:g} m"
        )


BAR_WIDTH = 30  # characters of the progress bar drawn on a terminal's stderr


class _Bar:
    """A progress bar redrawn in place on stderr once a table takes longer than a second.

    Only on a terminal: a pipe or file gets the per-table lines instead, never carriage
    returns, and stdout (the JSON) is never written to.
    """

    def __init__(self, total_cells: int) -> None:
        self.total, self.done, self.label = total_cells, 0, ""
        self.start = time.monotonic()
        self.tty = sys.stderr.isatty()
        self.drawn = False

    def row(self, cells: int) -> None:
        """Count a solved row and redraw the bar (terminal only)."""
        self.done += cells
        elapsed = time.monotonic() - self.start
        if self.tty and elapsed > PROGRESS_AFTER_S:
            filled = BAR_WIDTH * self.done // max(1, self.total)
            sys.stderr.write(f"\rrex reach [{'#' * filled}{'.' * (BAR_WIDTH - filled)}] "
                             f"{100 * self.done // max(1, self.total):3d} % {self.label:<14} "
                             f"{elapsed:.0f} s")
            sys.stderr.flush()
            self.drawn = True

    def job(self, k: int, jobs: int, label: str) -> None:
        """A new tool and heading starts: name it (a line when stderr is not a terminal)."""
        self.label = label
        elapsed = time.monotonic() - self.start
        if not self.tty and elapsed > PROGRESS_AFTER_S:
            print(f"rex reach: {k}/{jobs} done, now {label} ({elapsed:.0f} s)", file=sys.stderr,
                  flush=True)

    def close(self) -> None:
        """End the bar's line so what follows starts clean."""
        if self.drawn:
            sys.stderr.write("\n")
            sys.stderr.flush()


def _table(arm: RexArm, box: Box, resolution_m: float, tools: Sequence[str]) -> list[ReachShare]:
    """Every tool the truck carries and heading (the scanner only looks down), with progress."""
    jobs = [(tool, heading) for tool in tools
            for heading in (HEADINGS if tool != "scanner" else ("down",))]
    sizes = [hi - lo for lo, hi in zip(box.lo, box.hi, strict=True)]
    cells = math.prod(max(1, round(s / resolution_m)) for s in sizes)
    bar = _Bar(cells * len(jobs))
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
