"""`rex reach WORLD`: the share of the site each tool can work from the truck, per heading."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING, Any

from rex_bt.commands.arg_types import positive
from rex_bt.commands.reach_grid import MAX_REACH_CELLS
from rex_bt.world.units import format_count

if TYPE_CHECKING:  # the arm (pinocchio, coal) loads in reach_table, when a table is asked for
    pass

MIN_RESOLUTION_M = 0.01  # below 1 cm the grid says nothing the arm's own accuracy does not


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


def run(args: argparse.Namespace) -> int:
    """Print the reach table (rex_bt.commands.reach_table.run)."""
    from rex_bt.commands import reach_table

    return reach_table.run(args)




