"""Random worlds: the paper's "randomly providing information about object locations and sizes".

Worlds are valid by construction (every object inside the site, at least `MIN_GAP_IN` from every
other) and checked by loading them through `load_scenario_text`. Same seed, same text.
Lengths are whole inches (`units: in`), so the text is exact.

`ground="realistic"` (issue 13) adds, from a second random stream so that the ideal world's text
stays what it was: a `ground:` section (soil, clutter, sensor errors), map offsets on the mapped
objects and now and then a phantom `map_only:` record (`rex_bt.world.worldgen_ground`).
"""

from __future__ import annotations

import numpy as np

from rex_bt.errors import RexError
from rex_bt.world.depth_ranges import (
    MAX_HALF_SECTION_IN,
    SOIL_BELOW_IN,
    DepthRange,
    check_fits,
    site_depth_for,
)
from rex_bt.world.geometry import Cuboid
from rex_bt.world.scenario import load_scenario_text
from rex_bt.world.worldgen_ground import GROUNDS, MappedLine, realistic_lines

MIN_GAP_IN = 8  # clearance kept between any two objects [in]
PIPE_SECTIONS_IN = (2, 4, 6, 8)
PIPE_MATERIALS = ("steel", "cast_iron", "plastic", "concrete", "cable", "clay_tile")
TARGET_MATERIALS = ("steel", "steel", "cast_iron", "plastic")
MAX_TRIES = 500


class WorldgenError(RexError):
    """The requested world cannot be generated (e.g. too many obstructions for the site)."""


def _faces_cuboid(x0: int, x1: int, y0: int, y1: int, d0: int, d1: int) -> Cuboid:
    """Face cuboid in inches (depth positive down); only used for spacing checks."""
    return Cuboid((x0, y0, -d1), (x1, y1, -d0))


def _clear(box: Cuboid, placed: list[Cuboid]) -> bool:
    return not any(box.inflated(MIN_GAP_IN).overlaps(other) for other in placed)


def _pipe(
    rng: np.random.Generator, site_in: tuple[int, int, int], min_depth_in: int, max_depth_in: int,
    axis_in: DepthRange | None = None,
) -> tuple[str, Cuboid, dict[str, int]] | None:
    """Make a random pipe across the whole site along x or y; None when the depth range is empty.

    The pipe lies within `min_depth_in`..`max_depth_in` [in]; with `axis_in`, its axis depth too.
    """
    lx, wy, _ = site_in
    section = int(rng.choice(PIPE_SECTIONS_IN))
    axis = "x" if rng.random() < 0.5 else "y"
    lo_d = min_depth_in + section // 2
    hi_d = max_depth_in - section // 2
    if axis_in is not None:
        lo_d, hi_d = max(lo_d, axis_in.min_in), min(hi_d, axis_in.max_in)
    across_len = wy if axis == "x" else lx
    if hi_d < lo_d or across_len < section + 12:
        return None
    depth = int(rng.integers(lo_d, hi_d + 1))
    across = int(rng.integers(6 + section // 2, across_len - 6 - section // 2 + 1))
    h = section // 2
    if axis == "x":
        box = _faces_cuboid(0, lx, across - h, across + h, depth - h, depth + h)
        start, end = (0, across, depth), (lx, across, depth)
    else:
        box = _faces_cuboid(across - h, across + h, 0, wy, depth - h, depth + h)
        start, end = (across, 0, depth), (across, wy, depth)
    geo = f"two_point: {{from: {list(start)}, to: {list(end)}, section: [{section}, {section}]}}"
    return geo, box, {"axis_depth": depth}


def _rock(
    rng: np.random.Generator, site_in: tuple[int, int, int]
) -> tuple[str, Cuboid, dict[str, int]] | None:
    """Make a random rock, 6 to 18 in on a side, wholly inside the site."""
    lx, wy, dz = site_in
    sx, sy, sz = (int(v) for v in rng.integers(6, 19, size=3))
    if sx >= lx or sy >= wy or sz + 6 >= dz:
        return None
    x0 = int(rng.integers(0, lx - sx + 1))
    y0 = int(rng.integers(0, wy - sy + 1))
    d0 = int(rng.integers(6, dz - sz + 1))
    box = _faces_cuboid(x0, x0 + sx, y0, y0 + sy, d0, d0 + sz)
    geo = (
        f"faces: {{min_x: {x0}, max_x: {x0 + sx}, min_y: {y0}, max_y: {y0 + sy}, "
        f"min_depth: {d0}, max_depth: {d0 + sz}}}"
    )
    return geo, box, {}


def movable_truck_line(lx_in: int, wy_in: int) -> str:
    """A movable truck's line [in]: parked as the fixed one is, free to re-park off the site."""
    near, far = 32, 72  # the base 32 in off the site keeps its body off the scanner's way
    return ("truck: {movable: true, move_time: 10 min, region: ["
            f"{{x: [-{far}, -{near}], y: [-24, {wy_in + 24}]}}, "
            f"{{x: [0, {lx_in}], y: [-{far}, -{near}]}}, "
            f"{{x: [0, {lx_in}], y: [{wy_in + near}, {wy_in + far}]}}]}}")


def generate_world_text(
    seed: int,
    obstructions: int = 2,
    site_ft: tuple[float, float, float] = (5.0, 5.0, 5.0),
    ground: str = "ideal",
    site_depth: DepthRange | None = None,
    target_depth: DepthRange | None = None,
    movable_truck: bool = False,
) -> str:
    """Return the YAML of a random valid world (one target, `obstructions` others), from `seed`.

    With `site_depth` the site's depth, and with `target_depth` the target's axis depth, are
    drawn from those ranges [in] (issue 24), from a stream of their own: without them the world
    is the one the seed always made. With `movable_truck` the truck may re-park beside the
    site (issue 24): behind its end, or along either side (`movable_truck_line`).

    Args:
        seed: the world's random seed (same seed and options, same text).
        obstructions: how many objects besides the target (pipes, and rocks one time in four).
        site_ft: the site's length, width and depth [ft] (the depth unless `site_depth`).
        ground: `ideal`, or `realistic` for soil, clutter, sensor errors and map offsets.
        site_depth: the range the site's depth is drawn from [in], or None.
        target_depth: the range the target's axis depth is drawn from [in], or None.
        movable_truck: the truck may re-park within a region beside the site.

    Returns:
        The world file's text, checked by loading it.

    Raises:
        WorldgenError: an unknown ground, negative obstructions, a site under 2 ft on a side,
            or no room for the target or the obstructions.
        DepthRangeError: a target range that no site of the range can hold.
    """
    if ground not in GROUNDS:
        raise WorldgenError(f"ground must be one of {', '.join(GROUNDS)}, got {ground!r}")
    if obstructions < 0:
        raise WorldgenError(f"obstructions must be zero or more, got {obstructions}")
    site_in = _site_in(seed, site_ft, site_depth, target_depth)
    rng = np.random.default_rng(seed)
    target = _target(rng, site_in, site_ft, target_depth)
    lines, mapped = _target_lines(rng, seed, obstructions, site_in, target, movable_truck)
    _add_obstructions(rng, lines, mapped, site_in, site_ft, obstructions, [target[1]])
    if ground == "realistic":
        lines = realistic_lines(seed, lines, mapped, site_in)
    text = "\n".join(lines) + "\n"
    load_scenario_text(text, f"<random world seed {seed}>")  # valid by construction; check anyway
    return text


def _site_in(
    seed: int, site_ft: tuple[float, float, float], site_depth: DepthRange | None,
    target_depth: DepthRange | None,
) -> tuple[int, int, int]:
    """The site's size in whole inches, its depth drawn from `site_depth` when given."""
    lx, wy, dz = (round(v * 12) for v in site_ft)
    depth_rng = np.random.default_rng([seed, 24])
    if site_depth is not None:
        if target_depth is not None:
            check_fits(site_depth, target_depth)
        span = site_depth_for(site_depth, target_depth)
        dz = int(depth_rng.integers(span.min_in, span.max_in + 1))
    elif target_depth is not None:
        check_fits(DepthRange(dz, dz), target_depth)
    site_in = (lx, wy, dz)
    if min(site_in) < 24:
        raise WorldgenError(f"site must be at least 2 ft on each side, got {site_ft} ft")
    return site_in


def _target(
    rng: np.random.Generator, site_in: tuple[int, int, int], site_ft: tuple[float, float, float],
    target_depth: DepthRange | None,
) -> tuple[str, Cuboid, dict[str, int]]:
    """The target pipe: mostly 2 ft to 5 ft deep (inside sensor range), 6 in of soil below it."""
    dz = site_in[2]
    # drawn even with a target range, so that the stream stays the one the seed always made
    max_target_depth = min(dz - 6, 60 if rng.random() < 0.9 else dz - 6)
    axis_in = None
    if target_depth is not None:  # the range, as far as this site's depth holds it
        max_target_depth = dz - SOIL_BELOW_IN
        axis_in = DepthRange(target_depth.min_in,
                             min(target_depth.max_in, dz - SOIL_BELOW_IN - MAX_HALF_SECTION_IN))
    for _ in range(MAX_TRIES):
        shallowest = 24 if max_target_depth > 30 and axis_in is None else 6
        target = _pipe(rng, site_in, shallowest, max_target_depth, axis_in)
        if target is not None:
            return target
    raise WorldgenError(f"no room for a target in a {site_ft} ft site")


def _target_lines(
    rng: np.random.Generator, seed: int, obstructions: int, site_in: tuple[int, int, int],
    target: tuple[str, Cuboid, dict[str, int]], movable_truck: bool = False,
) -> tuple[list[str], list[MappedLine]]:
    """The world's header (a movable truck's line too) and target record, and its mapped line."""
    lx, wy, dz = site_in
    uncertainty = int(rng.integers(1, 7))
    material = str(rng.choice(TARGET_MATERIALS))
    lines = [
        f"# Random world, seed {seed}: one target and {obstructions} obstruction(s).",
        "# Generated by `rex new-world`; lengths in inches, depth positive down.",
        f"name: random_{seed}",
        "units: in",
        f"site: {{length_x: {lx}, width_y: {wy}, depth: {dz}}}",
        *([movable_truck_line(lx, wy)] if movable_truck else []),
        "objects:",
        "  - name: target",
        "    role: target",
        f"    material: {material}",
        f"    carries_gas: {'true' if material in ('steel', 'plastic') else 'false'}",
        f"    {target[0]}",
        f"    map: {{uncertainty: {uncertainty} in}}",
    ]
    return lines, [MappedLine(len(lines) - 1, target[1], uncertainty)]


def _add_obstructions(
    rng: np.random.Generator, lines: list[str], mapped: list[MappedLine],
    site_in: tuple[int, int, int], site_ft: tuple[float, float, float], obstructions: int,
    placed: list[Cuboid],
) -> None:
    """Append `obstructions` records, each `MIN_GAP_IN` from every placed object, half mapped."""
    for k in range(obstructions):
        for _ in range(MAX_TRIES):
            rock = rng.random() < 0.25
            made = _rock(rng, site_in) if rock else _pipe(rng, site_in, 6, site_in[2] - 4)
            if made is not None and _clear(made[1], placed):
                break
        else:
            raise WorldgenError(
                f"cannot fit {obstructions} obstructions {MIN_GAP_IN} in apart "
                f"in a {site_ft} ft site"
            )
        placed.append(made[1])
        lines += [
            f"  - name: obstruction_{k + 1}",
            "    role: obstruction",
            f"    material: {'rock' if rock else str(rng.choice(PIPE_MATERIALS))}",
            f"    {made[0]}",
        ]
        if rng.random() < 0.5:
            unc = int(rng.integers(1, 7))
            lines.append(f"    map: {{uncertainty: {unc} in}}")
            mapped.append(MappedLine(len(lines) - 1, made[1], unc))
