"""Depth ranges for random worlds (issue 24): `5ft-8ft` for the site, `3.5ft-6.5ft` for the target.

A range is two lengths joined by a dash, each with its unit or in feet when bare. Random worlds
draw whole inches from it. The target's depth is its axis depth, and a pipe of the generator's
largest section still needs `SOIL_BELOW_IN` of soil under it, so a target range is refused when
its deepest target could not fit in the deepest site.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

from rex_bt.errors import RexError
from rex_bt.world.units import UnitError, m_to_in, parse_length

SOIL_BELOW_IN = 6  # soil kept below a random target [in]
MAX_HALF_SECTION_IN = 4  # half the largest random pipe section [in] (worldgen.PIPE_SECTIONS_IN)
_RANGE = re.compile(r"^\s*([^-]+?)\s*-\s*([^-]+?)\s*$")


class DepthRangeError(RexError):
    """A depth range that is not two lengths, runs backwards, or does not fit the site."""


@dataclass(frozen=True)
class DepthRange:
    """Depths from `min_in` to `max_in`, whole inches, positive down."""

    min_in: int
    max_in: int

    def __str__(self) -> str:
        return f"{self.min_in} in-{self.max_in} in"


def parse_depth_range(text: str, option: str) -> DepthRange:
    """`A-B` (each a length, bare numbers in feet) as whole inches; min > max is refused."""
    want = "a depth range such as 5ft-8ft"
    match = _RANGE.match(text) if text.isascii() else None
    if match is None:
        raise DepthRangeError(f"{option}: expected {want}, found {text!r}")
    try:
        lo_m, hi_m = (parse_length(part, "ft") for part in match.groups())
    except UnitError as err:
        raise DepthRangeError(f"{option}: expected {want} ({err.expected}), "
                              f"found {err.found}") from None
    lo_in, hi_in = round(m_to_in(lo_m)), round(m_to_in(hi_m))
    if lo_m <= 0.0 or not math.isfinite(hi_m) or hi_in > 1200:
        raise DepthRangeError(f"{option}: expected depths above 0 and at most 100 ft, "
                              f"found {text!r}")
    if lo_in > hi_in:
        raise DepthRangeError(f"{option}: expected the shallower depth first (min <= max), "
                              f"found {lo_in} in-{hi_in} in")
    return DepthRange(lo_in, hi_in)


def check_fits(site: DepthRange, target: DepthRange) -> None:
    """Refuse a target range whose deepest target no site of the range can hold."""
    need = target.max_in + MAX_HALF_SECTION_IN + SOIL_BELOW_IN
    if need > site.max_in:
        raise DepthRangeError(
            f"--target-depth: expected targets that fit the site ({target.max_in} in deep needs "
            f"a site {need} in deep, with {SOIL_BELOW_IN} in of soil below), found a site at most "
            f"{site.max_in} in deep")


def site_depth_for(site: DepthRange, target: DepthRange | None) -> DepthRange:
    """The site depths a world may draw: deep enough for the shallowest target of the range."""
    if target is None:
        return site
    floor = target.min_in + MAX_HALF_SECTION_IN + SOIL_BELOW_IN
    return DepthRange(max(site.min_in, floor), site.max_in)
