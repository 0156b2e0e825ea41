"""Openings that fit the arm (issue 24): bench the top of a hole where an arm link grazes it.

A deep hole dug as narrow as its tool leaves no room for the links behind the tool: the flange,
the wrist or the telescope meets the hole's wall (or the ground at its edge) a centimetre past
the slack. Trench practice for depth (benching, OSHA 1926 Subpart P) is to widen the top. The
planning step here takes the failure's geometry (the soil the link's volume met along the leg,
`robot.graze`) and returns the bench that removes it: that soil, `openings.margin` wider and
deeper, up to the ground, so nothing overhangs. The rulebook's `openings` section bounds the
cost: how far past the opening (or the site's edge) a bench may reach, how deep it may go (only
the upper part of a hole is benched), and how many benches one command may have. With
`openings.widen_shank`, soil the tool's own shank meets (a lance leaning against the wall of a
deep, narrow trench) is widened at any depth, the width limit still holding.

Where a bench reaches past the site's footprint or into a known object's tolerance zone, the
air knife cuts it: it cannot harm what it meets, so soil no scan has looked at is safe to clear.
"""

from __future__ import annotations

from dataclasses import dataclass

from rex_bt.interface import ToolName
from rex_bt.knowledge.rulebook import Rulebook
from rex_bt.world.geometry import Cuboid
from rex_bt.world.units import m_to_in

BENCH_RULE = "openings::bench"


@dataclass(frozen=True)
class Bench:
    """Soil to remove so a link fits: where, with which tool, and why, in a sentence."""

    volume: Cuboid
    tool: ToolName
    reason: str


def _inches(length_m: float) -> str:
    return f"{m_to_in(length_m):.0f} in"


def _reach_past(bench: Cuboid, opening: Cuboid) -> float:
    """How far the bench reaches past the opening's footprint, the most along x or y [m]."""
    return max(0.0, *(opening.lo[k] - bench.lo[k] for k in (0, 1)),
               *(bench.hi[k] - opening.hi[k] for k in (0, 1)))


def _wide_enough(bench: Cuboid, side: str, width_m: tuple[float, float]) -> Cuboid:
    """The bench at least the tool's cut wide: grown away from the opening, else both ways."""
    lo, hi = list(bench.lo), list(bench.hi)
    for k, axis in enumerate("xy"):
        short = width_m[k] - (hi[k] - lo[k])
        if short <= 0.0:
            continue
        if side == f"-{axis}":
            lo[k] -= short
        elif side == f"+{axis}":
            hi[k] += short
        else:
            lo[k], hi[k] = lo[k] - short / 2, hi[k] + short / 2
    return Cuboid((lo[0], lo[1], lo[2]), (hi[0], hi[1], hi[2]))


def plan_bench(
    link: str,
    soil: Cuboid,
    opening: Cuboid,
    site: Cuboid,
    rules: Rulebook,
    mounted: ToolName,
    in_zone: bool,
    side: str = "over",
    width_m: tuple[float, float] = (0.0, 0.0),
) -> Bench | str:
    """The bench that clears `soil` for `link`, or why none may be cut (a clause).

    Args:
        link: the arm link that met the soil (flange, telescope, ...).
        soil: the box of the soil its volume met along the failed leg, site frame [m].
        opening: the hull of the hole the tool works in (the domain and what is dug) [m].
        site: the site [m]; the ground is its top.
        rules: the rulebook (its `openings` section).
        mounted: the tool the command was for; it cuts the bench where it may.
        in_zone: the bench would enter a known object's tolerance zone (the auger may not).
        side: which side of the opening the soil lies on (-x, +x, -y, +y, over).
        width_m: the cut of the tool that cuts it (x, y) [m]: no bench is narrower.
    """
    margin = rules.openings.margin_m
    top = site.hi[2]
    bench = Cuboid((soil.lo[0] - margin, soil.lo[1] - margin, soil.lo[2] - margin),
                   (soil.hi[0] + margin, soil.hi[1] + margin, top))
    bench = _wide_enough(bench, side, width_m)
    depth = top - bench.lo[2]
    shank = link == mounted and rules.openings.widen_shank  # the hole's wall, at any depth
    if depth > rules.openings.max_depth_m and not shank:
        return (f"the {link} meets soil {_inches(top - soil.lo[2])} deep, deeper than a bench "
                f"may go (openings.max_depth {_inches(rules.openings.max_depth_m)})")
    past = max(_reach_past(bench, opening), _reach_past(bench, site))
    if past > rules.openings.max_widen_m:
        return (f"the {link} would need the opening {_inches(past)} wider, more than "
                f"openings.max_widen ({_inches(rules.openings.max_widen_m)})")
    beyond_site = _reach_past(bench, site) > 0.0
    tool: ToolName = "secondary" if (beyond_site or in_zone) else mounted
    where = "past the site's edge, " if beyond_site else ""
    return Bench(bench, tool, (
        f"the {link} grazes the soil {_inches(top - soil.lo[2])} below the ground: bench the "
        f"opening {_inches(past)} wider there, {where}{_inches(depth)} deep to the surface, "
        f"with the {'air knife' if tool == 'secondary' else 'auger'}, and try again "
        f"(openings.widen)"))
