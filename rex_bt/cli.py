"""The `rex` command: thin; each subcommand lives in `rex_bt.commands.<name>`."""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

from rex_bt.errors import RexError
from robot.errors import RobotError

# Each module exposes `register(subparsers)`, which adds its parser and sets `func(args) -> int`.
COMMAND_MODULES = (
    "validate",
    "new_world",
    "reach",
    "run",
    "tree",
    "compare",
    "campaign",
    "console",
)


def build_parser() -> argparse.ArgumentParser:
    """The whole command line, from the command modules that are present."""
    parser = argparse.ArgumentParser(prog="rex", description="REX Monitor/Controller")
    sub = parser.add_subparsers(dest="command", required=True)
    for name in COMMAND_MODULES:
        try:
            module = importlib.import_module(f"rex_bt.commands.{name}")
        except ModuleNotFoundError as err:
            if err.name == f"rex_bt.commands.{name}":
                continue
            raise
        module.register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point: parse, run, and turn our errors into one line and exit status 2."""
    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args))
    except (RexError, RobotError) as err:
        print(f"rex: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("rex: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
