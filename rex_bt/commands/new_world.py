"""`rex new-world --seed N`: write a random valid world file (stdout, or --out FILE)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from rex_bt.commands.arg_types import SEED, add_depth_ranges, positive, whole
from rex_bt.errors import WorldFileError


def register(subparsers: Any) -> None:
    """Add the `new-world` subcommand."""
    parser = subparsers.add_parser(
        "new-world", help="generate a random valid world file",
        description="Write a random world (one target pipe and some obstructions, whole inches) "
        "that `rex validate` accepts; the same seed gives the same file.",
    )
    parser.add_argument(
        "--seed", type=SEED, required=True, help="random seed (same seed, same world)"
    )
    parser.add_argument("--obstructions", type=whole(0, 50), default=2,
                        help="number of obstructions (0 to 50)")
    parser.add_argument(
        "--ground", choices=("ideal", "realistic"), default="ideal",
        help="ideal: the original sensors and exact maps; realistic: soil, clutter, sensor "
        "misses and errors, maps off their objects and phantom records (issue 13)",
    )
    parser.add_argument("--out", type=Path, default=None, help="file to write (default: stdout)")
    parser.add_argument(
        "--site-ft", type=positive(2.0, 100.0, "ft"), nargs=3, metavar=("X", "Y", "Z"),
        default=(5.0, 5.0, 5.0),
        help="site length, width and depth [ft]",
    )
    add_depth_ranges(parser)
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Generate the world and print or write it."""
    from rex_bt.world.worldgen import generate_world_text  # numpy: only when a world is made

    text = generate_world_text(args.seed, args.obstructions, tuple(args.site_ft), args.ground,
                               args.site_depth, args.target_depth, args.movable_truck)
    if args.out is None:
        print(text, end="")
        return 0
    try:
        args.out.write_text(text, encoding="utf-8")
    except OSError as err:
        raise WorldFileError(
            str(args.out), "(file)", "a writable path", err.strerror or "an error"
        ) from None
    return 0
