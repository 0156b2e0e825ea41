"""Checked argparse types: a bad option value is one line and exit status 2, before any work."""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable

from rex_bt.record.bounds import MAX_SEED


def _number(text: str, want: str) -> float:
    try:  # ASCII only: float() and int() also read Arabic-Indic and other digits ('٥')
        if not text.isascii():
            raise ValueError(text)
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected {want}, found {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"expected {want}, found {text!r}")
    return value


def whole(lo: int, hi: int | None = None, what: str = "a whole number") -> Callable[[str], int]:
    """An integer option from `lo` to `hi` (no upper bound when None)."""
    want = f"{what} >= {lo}" if hi is None else f"{what} from {lo} to {hi}"

    def parse(text: str) -> int:
        try:
            if not text.isascii():
                raise ValueError(text)
            value = int(text.strip())
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected {want}, found {text!r}") from None
        if value < lo or (hi is not None and value > hi):
            raise argparse.ArgumentTypeError(f"expected {want}, found {value}")
        return value

    return parse


def positive(lo: float = 0.0, hi: float | None = None, unit: str = "") -> Callable[[str], float]:
    """A finite number above `lo` (at least `lo` when `lo` > 0) and at most `hi`."""
    suffix = f" {unit}" if unit else ""
    want = f"a finite number above {lo:g}{suffix}" if lo == 0 else \
        f"a finite number of at least {lo:g}{suffix}"
    if hi is not None:
        want += f" and at most {hi:g}{suffix}"

    def parse(text: str) -> float:
        value = _number(text, want)
        if (value <= 0 if lo == 0 else value < lo) or (hi is not None and value > hi):
            raise argparse.ArgumentTypeError(f"expected {want}, found {text!r}")
        return value

    return parse


SEED = whole(0, MAX_SEED, "a seed, a whole number")
PORT = whole(0, 65535, "a TCP port")  # 0: the system picks a free one


def rules_help() -> str:
    """The --rules help: the shipped rulebook names, found in the knowledge folder."""
    from rex_bt.knowledge.rulebook import shipped_names

    return (f"a rulebook YAML file or a shipped name ({', '.join(shipped_names())}; default "
            "paper1985)")


def depth_range(option: str) -> Callable[[str], object]:
    """A depth range option such as `5ft-8ft` (`rex_bt.world.depth_ranges`): min <= max."""
    from rex_bt.world.depth_ranges import DepthRangeError, parse_depth_range

    def parse(text: str) -> object:
        try:
            return parse_depth_range(text, option)
        except DepthRangeError as err:
            raise argparse.ArgumentTypeError(str(err).removeprefix(f"{option}: ")) from None

    return parse


def add_depth_ranges(parser: argparse.ArgumentParser) -> None:
    """The random world's --site-depth and --target-depth ranges (issue 24)."""
    parser.add_argument("--site-depth", type=depth_range("--site-depth"), default=None,
                        metavar="MIN-MAX", help="draw each site's depth from this range, "
                        "e.g. 5ft-8ft (bare numbers in feet; overrides --site-ft's Z)")
    parser.add_argument("--target-depth", type=depth_range("--target-depth"), default=None,
                        metavar="MIN-MAX", help="draw each target's axis depth from this range, "
                        "e.g. 3.5ft-6.5ft; it must fit the site with 6 in of soil below")
    parser.add_argument("--movable-truck", action="store_true",
                        help="the truck may re-park off the site when the arm cannot reach "
                        "(issue 24)")
