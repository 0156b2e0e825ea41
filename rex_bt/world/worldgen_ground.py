"""The realistic ground of random worlds (issue 13): soil, clutter, wrong maps, phantom records.

Drawn from their own random stream (`[seed, 13]`), so an ideal world's text never changes.
The distributions (inches unless said):

- soil: 20 % dry sand (radar attenuation 0.5-3 dB/m), 60 % moist loam (3-12), 20 % wet clay
  (20-40): the low-loss range of field surveys is 0.1-21.5 dB/m, and a 30 mS/m soil loses
  about 10 dB/m (Annan); clay and water are what blind radar;
- clutter: 0.1-0.6 echoing rocks and roots per m2 of site;
- sensor errors: Student-t with 3-6 degrees of freedom, per-object bias of 0.5-1.5 sigma;
- each mapped object: 50 % drawn within its stated accuracy, 35 % off by 6-18 in, 15 % off by
  18-36 in, across its line and in depth (records, PAS 128 QL-D, are often worse than stated);
- 30 % of worlds carry one phantom record: a mapped pipe with nothing in the ground.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rex_bt.world.geometry import Cuboid

GROUNDS = ("ideal", "realistic")
SOILS = (("dry_sand", 0.2, (0.5, 3.0)), ("moist_loam", 0.6, (3.0, 12.0)),
         ("wet_clay", 0.2, (20.0, 40.0)))
PHANTOM_CHANCE = 0.3
PHANTOM_MATERIALS = ("clay_tile", "cast_iron", "plastic", "concrete")


@dataclass(frozen=True)
class MappedLine:
    """A `map:` line of the ideal text: where it is, the true object's box [in], its accuracy."""

    index: int
    box_in: Cuboid
    uncertainty_in: int


def _offset_in(rng: np.random.Generator, box: Cuboid, uncertainty_in: int) -> list[int]:
    """How far the map draws the object off its true place [in]: across its line, and in depth."""
    kind = rng.random()
    if kind < 0.5:
        size = rng.uniform(0, uncertainty_in)
    elif kind < 0.85:
        size = rng.uniform(6, 18)
    else:
        size = rng.uniform(18, 36)
    axis = max(range(2), key=lambda i: box.size[i])  # the pipe's own axis: a shift along it is moot
    across = [0.0, 0.0]
    across[1 - axis] = size * (1 if rng.random() < 0.5 else -1)
    depth = rng.normal(0.0, size / 3)
    return [round(across[0]), round(across[1]), round(depth)]


def realistic_lines(
    seed: int, lines: list[str], mapped: list[MappedLine], site_in: tuple[int, int, int],
) -> list[str]:
    """The ideal world's lines with a `ground:` section, map offsets and maybe a phantom record."""
    rng = np.random.default_rng([seed, 13])
    out = list(lines)
    names = [s[0] for s in SOILS]
    soil = int(rng.choice(len(SOILS), p=[s[1] for s in SOILS]))
    lo, hi = SOILS[soil][2]
    out.insert(5, (
        f"ground: {{sensing: realistic, radar_attenuation_db_per_m: {rng.uniform(lo, hi):.1f}, "
        f"clutter_per_m2: {rng.uniform(0.1, 0.6):.2f}, error_dof: {rng.uniform(3, 6):.1f}, "
        f"bias: {rng.uniform(0.5, 1.5):.2f}}}  # {names[soil]}"
    ))
    for line in mapped:
        dx, dy, dd = _offset_in(rng, line.box_in, line.uncertainty_in)
        out[line.index + 1] = (f"    map: {{uncertainty: {line.uncertainty_in} in, "
                               f"offset: [{dx}, {dy}, {dd}]}}")
    if rng.random() < PHANTOM_CHANCE:
        lx, wy, dz = site_in
        depth = int(rng.integers(12, max(13, dz - 12)))
        section = int(rng.choice((4, 6, 8)))
        if rng.random() < 0.5:
            across = int(rng.integers(section, wy - section))
            geo = f"{{from: [0, {across}, {depth}], to: [{lx}, {across}, {depth}], "
        else:
            across = int(rng.integers(section, lx - section))
            geo = f"{{from: [{across}, 0, {depth}], to: [{across}, {wy}, {depth}], "
        out += [
            "map_only:  # a record with nothing in the ground (abandoned, or drawn wrong)",
            "  - name: phantom_1",
            f"    material: {rng.choice(PHANTOM_MATERIALS)}",
            f"    two_point: {geo}section: [{section}, {section}]}}",
            f"    uncertainty: {int(rng.integers(2, 9))} in",
        ]
    return out  # a phantom may lie over a real object: the scan then takes it for the record
