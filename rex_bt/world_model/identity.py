"""Identity (issue 28): whether what a tool uncovered is the target the work order names.

The target record keeps what the map or the work order knows (section, material, whether it
carries gas, direction). A close view (`interface.Observation`) is matched against it by Bayes
over two hypotheses, "the target" and "some other buried object", with even priors:

- the target: the seen section is the record's, off by the view's error and the record's own
  (`RECORD_SECTION_SIGMA_M`, nominal against outside diameters); the class seen is the
  record's, or its look-alike's with the view's stated confusion; the axis is the record's;
- another object: any section up to `OTHER_SECTION_RANGE_M`, any of the classes.

The posterior of the first is the confidence the listing prints. Where a line lies is weighed
apart (`Place`), against the other lines of the target's kind (`knowledge.verification`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from rex_bt.interface import Locate, Observation
from rex_bt.world.geometry import Cuboid
from rex_bt.world.scenario_types import MapRecord
from rex_bt.world.units import m_to_in

RECORD_SECTION_SIGMA_M = 0.00635  # a record's stated section against the pipe's outside [m]
OTHER_SECTION_RANGE_M = 0.6  # another object's section: anything up to this [m]
MATERIAL_CLASSES = 8  # steel, cast iron, plastic, concrete, rock, cable, clay tile, wood
LOOKALIKE: dict[str, str] = {"steel": "cast_iron", "cast_iron": "steel",
                             "plastic": "clay_tile", "clay_tile": "plastic"}
AXIS_NAMES = ("x", "y", "z")
PIPE_ASPECT = 3.0
MAP_BLUNDER = 0.2  # the chance a record is off by more than it states (an assumed figure)
MIN_MAP_SIGMA_M = 0.0254  # a record's stated accuracy is never taken as finer than this [m]


@dataclass(frozen=True)
class Place:
    """Where the target should be: the drawn line (or the locator's reading) and how surely."""

    drawn: Cuboid
    drawn_sigma_m: float
    axis: int
    reach_m: float  # how far off a record may be found (the rulebook's search reach) [m]
    site: Cuboid
    locate: Locate | None = None

    def density(self, box: Cuboid, uncertainty_m: float = 0.0) -> float:
        """How well a line in `box` fits the target's place (a density across and in depth).

        On the locator's reading when there is one (Gaussian); else on the drawn line, a Gaussian
        of the record's stated accuracy mixed with a chance `MAP_BLUNDER` of a record off by
        anything up to `reach_m` (uniform): a map is sometimes off by far more than it says.
        """
        across = 1 - self.axis if self.axis < 2 else 0
        centre = box.center
        if self.locate is not None:
            r = self.locate
            return (_gauss(centre[across] - r.across_m, math.hypot(r.sigma_across_m,
                                                                    uncertainty_m))
                    * _gauss(centre[2] - r.z_m, math.hypot(r.sigma_z_m, uncertainty_m)))
        sigma = max(self.drawn_sigma_m, MIN_MAP_SIGMA_M)
        out = 1.0
        for k in (across, 2):
            d = centre[k] - self.drawn.center[k]
            out *= (1.0 - MAP_BLUNDER) * _gauss(d, sigma) + MAP_BLUNDER / (2.0 * self.reach_m)
        return out


def _gauss(d: float, sigma: float) -> float:
    return math.exp(-0.5 * (d / sigma) ** 2) / (sigma * math.sqrt(2.0 * math.pi))


def long_axis(box: Cuboid) -> int | None:
    """The axis a pipe-like box runs along; None for a block."""
    axis = max(range(3), key=lambda i: box.size[i])
    if box.size[axis] < PIPE_ASPECT * max(box.size[i] for i in range(3) if i != axis):
        return None
    return axis


@dataclass(frozen=True)
class TargetRecord:
    """What the work order knows of the target: its section, class, gas and direction."""

    name: str
    section_m: tuple[float, float]  # width across its axis, height [m]
    material: str
    carries_gas: bool
    axis: int | None

    @classmethod
    def of(cls, record: MapRecord) -> TargetRecord:
        """The record of a map entry."""
        axis = long_axis(record.bounds)
        size = record.bounds.size
        along = axis if axis is not None else 0
        section = (size[1 - along], size[2]) if along < 2 else (size[0], size[1])
        return cls(record.name, section, record.material, record.carries_gas, axis)

    def describe(self) -> str:
        """`6 in steel` (the listing's words)."""
        return f"{_section(self.section_m)} {self.material.replace('_', ' ')}"


@dataclass(frozen=True)
class Match:
    """How surely a close view is the target, and the reason in words."""

    confidence: float
    why: str


def match(record: TargetRecord, seen: Observation) -> Match:
    """The posterior that `seen` is of the kind of the target of `record` (the module's doc)."""
    if record.axis is not None and seen.axis != record.axis:
        axis = AXIS_NAMES[seen.axis] if seen.axis is not None else "no axis"
        return Match(0.0, f"runs along {axis}, the target along {AXIS_NAMES[record.axis]}")
    sigma = math.hypot(seen.sigma_m, RECORD_SECTION_SIGMA_M)
    log_target = 0.0
    for got, want in zip(seen.section_m, record.section_m, strict=True):
        z = (got - want) / sigma
        log_target += -0.5 * z * z - math.log(sigma * math.sqrt(2.0 * math.pi))
    if seen.material == record.material:
        p_class = 1.0 - seen.confusion
    elif LOOKALIKE.get(record.material) == seen.material:
        p_class = seen.confusion
    else:
        p_class = 0.0
    if p_class <= 0.0:
        return Match(0.0, f"{seen.material.replace('_', ' ')}, the target "
                     f"{record.material.replace('_', ' ')}")
    log_target += math.log(p_class)
    log_other = -2.0 * math.log(OTHER_SECTION_RANGE_M) - math.log(MATERIAL_CLASSES)
    confidence = 1.0 / (1.0 + math.exp(min(log_other - log_target, 700.0)))
    return Match(confidence, f"section {_section(seen.section_m)} against "
                 f"{_section(record.section_m)}")


def describe_view(seen: Observation) -> str:
    """`6.1 in steel along x over 72 in` (what the close view showed)."""
    axis = f" along {AXIS_NAMES[seen.axis]}" if seen.axis is not None else ""
    bare = sum(b - a for a, b in seen.bare_m)
    return (f"{_section(seen.section_m, 1)} {seen.material.replace('_', ' ')}{axis}"
            f" over {m_to_in(bare):.0f} in")


def _section(section_m: tuple[float, float], digits: int = 0) -> str:
    """A section in inches: one figure for a round or square one, else width x height."""
    w, h = (m_to_in(v) for v in section_m)
    if abs(w - h) < 0.05 * max(w, h, 1e-9) + 10 ** -digits / 2:
        return f"{(w + h) / 2:.{digits}f} in"
    return f"{w:.{digits}f} x {h:.{digits}f} in"
