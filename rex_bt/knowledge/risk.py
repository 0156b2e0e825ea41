"""The strike risk the supervisor believes (issue 29): what no scan reported, where it digs.

Lines not where the supervisor believes them, as its prior has them: `unmapped_lines_per_m2` per m2
of site plan (rulebook `risk.unmapped_lines_per_m2`; the default 0.6 is what the random-world
population holds on seed 21's worlds: 0.32 unmapped lines, 0.09 unmapped rocks and 0.16 mapped lines
drawn more than 3 sigma off per m2; a crew should set it from its own records), each running the
site along x or y with even odds, across it anywhere, its centre at any depth from `MIN_DEPTH_M`
down, of a kind (material and section) from `PRIOR_KINDS` with even odds. A line strikes a
destructive command's volume when:

- it crosses the volume (its section overlaps it across and in depth: a line runs the site);
- no object the supervisor knows fills that place (its believed bounds);
- it has not run through space already dug or already charged (a tool would have uncovered it,
  or struck it there first);
- every scan whose footprint it ran under missed it: for each sensor kind and height, once (a
  look from the same height repeats the last), with the data sheet's chance
  (`world.sensor_sheet`) at the soil's attenuation as the survey states it; an ideal scanner
  misses only what is out of its range, too thin, or of a material it does not see.

The prior is so many lines, each placed as above, not a field of independent places: a volume
the planner chose because no scan reported anything in it is evidence that a line there was
missed (`selected`). The top slice, dug down to 6 in above the closest object found, holds by
construction only what the scans missed; conditioning on the lines found alone put 8.7 strikes
where 18 happened on seed 23's first 289 realistic worlds under `improved` (the top slice 2.9
against 13).

The expected number of such lines over the run's destructive commands is the strike rate; the
run's `predicted_strike_risk` is the chance of at least one, 1 - exp(-rate). No truth is read:
the model uses the world model, the scans as sent and the data sheet only.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt

from rex_bt.world.geometry import Cuboid
from rex_bt.world.scenario_types import SensorSpec
from rex_bt.world.sensor_sheet import detection_probability, ideal_sees
from rex_bt.world_model.looks import Look

IN_M = 0.0254
GRID_STEP_M = IN_M  # the prior's lines are placed on a 1 in grid, across and in depth [m]
MIN_DEPTH_M = 6 * IN_M  # the shallowest an unmapped line's centre lies [m]
PRIOR_MATERIALS = ("steel", "cast_iron", "plastic", "concrete", "cable", "clay_tile")
PRIOR_SECTIONS_M = (2 * IN_M, 4 * IN_M, 6 * IN_M, 8 * IN_M)
PRIOR_KINDS: tuple[tuple[str, float], ...] = tuple(
    (m, s) for m in PRIOR_MATERIALS for s in PRIOR_SECTIONS_M)
HALF_SECTIONS_M = tuple(section / 2 for section in PRIOR_SECTIONS_M)
TOP_CONTRIBUTORS = 3  # how many of the largest contributions the listing names


@dataclass(frozen=True)
class Contribution:
    """One destructive command's share of the run's strike rate."""

    command: str
    rate: float  # expected unreported lines crossing its volume


@dataclass
class StrikeRisk:
    """The run's ledger: each destructive command's rate, from what was known when it was sent."""

    site: Cuboid
    sensors: tuple[SensorSpec, ...]
    may_miss: bool  # the scanner's data sheet admits misses (a realistic ground)
    attenuation_db_per_m: float  # the soil's radar loss as the survey states it
    lines_per_m2: float
    contributions: list[Contribution] = field(default_factory=list)
    charged: list[Cuboid] = field(default_factory=list)

    @property
    def rate(self) -> float:
        """The expected number of strikes over the commands charged so far."""
        return sum(c.rate for c in self.contributions)

    @property
    def probability(self) -> float:
        """The chance of at least one strike over them (Poisson)."""
        return chance(self.rate)

    def largest(self, n: int = TOP_CONTRIBUTORS) -> list[Contribution]:
        """The `n` commands that carry most of the risk, largest first."""
        return sorted((c for c in self.contributions if c.rate > 0), key=lambda c: -c.rate)[:n]

    def charge(self, command: str, volume: Cuboid, known: Iterable[Cuboid],
               dug: Iterable[Cuboid], looks: Iterable[Look]) -> float:
        """Add a destructive command's rate (what it may strike that no scan reported)."""
        rate = self.command_rate(volume, [*known], [*dug, *self.charged], [*looks])
        self.contributions.append(Contribution(command, rate))
        self.charged.append(volume)
        return rate

    def command_rate(self, volume: Cuboid, known: Sequence[Cuboid], dug: Sequence[Cuboid],
                     looks: Sequence[Look]) -> float:
        """The expected number of unreported lines crossing `volume` (see the module's doc)."""
        if self.lines_per_m2 <= 0.0 or volume.intersection(self.site) is None:
            return 0.0
        site = self.site
        z = np.arange(site.lo[2] + GRID_STEP_M / 2, site.hi[2] - MIN_DEPTH_M, GRID_STEP_M)
        if z.size == 0:
            return 0.0
        area_m2 = site.size[0] * site.size[1]
        claimed = (*known, *dug)
        claimed_lo = np.array([b.lo for b in claimed], dtype=float).reshape(-1, 3)
        claimed_hi = np.array([b.hi for b in claimed], dtype=float).reshape(-1, 3)
        total = 0.0
        for axis in (0, 1):
            across = 1 - axis
            c = np.arange(site.lo[across] + GRID_STEP_M / 2, site.hi[across], GRID_STEP_M)
            near_lo, near_hi = _near_volume(volume, claimed_lo, claimed_hi, across)
            # a place's hit depends on the section only: worked out once for its six materials
            hits = dict(zip(PRIOR_SECTIONS_M, _unclaimed_by_half(
                c, z, HALF_SECTIONS_M, volume, near_lo, near_hi, across), strict=True))
            key: tuple[Any, ...] | None = None  # the looks' cover and what it is read with
            misses: dict[tuple[str, float], npt.NDArray[np.float64]] = {}
            share = 0.0
            for material, section in PRIOR_KINDS:
                hit = hits[section]
                if hit is None:
                    continue
                if key is None:  # hashed once a command and axis, not once a kind
                    key = (self.sensors, len(c), tuple(z.tolist()), _covered(c, across, looks),
                           self.attenuation_db_per_m, self.may_miss)
                    misses = _miss_tables(key)
                miss = misses.get((material, section))
                if miss is None:
                    sensors, n_across, depths, covered, attenuation, may_miss = key
                    miss = misses[(material, section)] = _missed(
                        sensors, n_across, depths, section / 2, material, section, covered,
                        attenuation, may_miss)
                share += selected(float((hit * miss).sum()) / hit.size,
                                  float((hit * (1.0 - miss)).sum()) / hit.size)
            total += 0.5 * share / len(PRIOR_KINDS)
        return self.lines_per_m2 * area_m2 * total


Covered = tuple[tuple[tuple[str, float], bytes], ...]  # per (kind, height): its columns, packed


def _covered(c: npt.NDArray[np.float64], across: int, looks: Sequence[Look]) -> Covered:
    """Where each sensor kind and height looked: one draw for every place any look passed over.

    A second look from the same height repeats the first, so the places are joined per key.
    A look's footprint spans the site's depth, so a place's cover depends on where it lies
    across only: per key, the across positions `c` it covers (as bytes: a cache key).
    """
    covered: dict[tuple[str, float], npt.NDArray[np.bool_]] = {}
    for look in looks:
        under = (c >= look.footprint.lo[across]) & (c <= look.footprint.hi[across])
        for kind in look.sensors:
            key = (kind, round(look.sensor_z_m, 3))
            covered[key] = covered[key] | under if key in covered else under
    return tuple((key, covered[key].tobytes()) for key in sorted(covered))


@functools.lru_cache(maxsize=4)  # both axes of the latest covers: older ones are not asked again
def _miss_tables(key: tuple[Any, ...]) -> dict[tuple[str, float], npt.NDArray[np.float64]]:
    """`_missed` per (material, section) for one key, filled as asked.

    The key is the sensors, the grid (across count, depths), the looks' cover, the soil's
    attenuation and whether the scanner may miss: all `_missed` reads but the kind. Commands
    between two scans share the tables.
    """
    return {}


def _missed(sensors: tuple[SensorSpec, ...], n_across: int, z: tuple[float, ...], half: float,
            material: str, section: float, covered: Covered, attenuation_db_per_m: float,
            may_miss: bool) -> npt.NDArray[np.float64]:
    """The chance every scan missed a line of this kind at each grid place (across, depth).

    Kept by `_miss_tables` (the looks change only when a scan is made). Each covered place's
    chance is multiplied by each key's miss in key order, as a grid of `where`s would.
    """
    miss = np.ones((n_across, len(z)))
    specs: dict[str, SensorSpec] = {s.kind: s for s in sensors}
    depth = np.asarray(z)
    for (kind, z_m), packed in covered:
        spec = specs.get(kind)
        under = np.frombuffer(packed, dtype=bool)
        if spec is None or not under.any():
            continue
        ranges = np.maximum(z_m - (depth + half), 0.05)  # the range depends on the depth only
        row = _detection_row(spec, material, section, tuple(ranges.tolist()),
                             attenuation_db_per_m, may_miss)
        miss[under] *= 1.0 - row
    miss.flags.writeable = False
    return miss


def selected(missed: float, reported: float) -> float:
    """A line's chance to lie, unreported, in a volume chosen where no scan reported anything.

    The planner digs a volume because nothing was reported there (the top slice stops above
    the closest object found), so the choice is evidence: a prior line would lie in it missed
    (`missed`, the share of its places in the volume times the chance every scan missed it
    there) or lie elsewhere; that it would lie there and be reported (`reported`) is ruled
    out. Bayes: missed / (1 - reported). Never below `missed`, never above 1; more attenuation
    or less scanning raises `missed` and lowers `reported`, so it never lowers the chance.
    """
    rest = 1.0 - reported
    return min(missed / rest, 1.0) if missed > 0.0 and rest > 0.0 else 0.0


def chance(rate: float) -> float:
    """The chance of at least one strike at this expected number of them (Poisson).

    Never -0.0 (the campaign CSV printed "-0.0"), and no overflow for a huge rate.
    """
    return -math.expm1(-rate) if rate > 0.0 else 0.0


@functools.lru_cache(maxsize=4096)
def _detection_row(spec: SensorSpec, material: str, section: float, ranges: tuple[float, ...],
                   attenuation_db_per_m: float, may_miss: bool) -> npt.NDArray[np.float64]:
    """The data sheet's chance of a detection at each range (a depth's), kept: commands repeat.

    The same sensor height and grid give the same ranges for every command of a run.
    """
    row = np.array([detection_probability(spec, material, section, r, attenuation_db_per_m)
                    if may_miss else float(ideal_sees(spec, material, section, r))
                    for r in ranges])
    row.flags.writeable = False
    return row


def _near_volume(volume: Cuboid, claimed_lo: npt.NDArray[np.float64],
                 claimed_hi: npt.NDArray[np.float64], across: int,
                 ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """The claimed boxes that can hold a place where a line crosses `volume` (across, depth).

    Such a place lies within a half-section of the volume, and a box holds it only within a
    half-section more: boxes farther than the widest section from the volume hold none, for
    any section (the count of the others at each place is the same).
    """
    reach = max(PRIOR_SECTIONS_M) + 1e-9  # two of the widest half-sections, and a hair
    keep = ((claimed_hi[:, across] > volume.lo[across] - reach)
            & (claimed_lo[:, across] < volume.hi[across] + reach)
            & (claimed_hi[:, 2] > volume.lo[2] - reach) & (claimed_lo[:, 2] < volume.hi[2] + reach))
    return claimed_lo[keep], claimed_hi[keep]


def _unclaimed(c: npt.NDArray[np.float64], z: npt.NDArray[np.float64], half: float,
               volume: Cuboid, claimed_lo: npt.NDArray[np.float64],
               claimed_hi: npt.NDArray[np.float64], across: int) -> npt.NDArray[np.bool_] | None:
    """Where a line of half-section `half` crosses `volume` and no claimed box; None: nowhere.

    `_unclaimed_by_half` for one half-section.
    """
    return _unclaimed_by_half(c, z, (half,), volume, claimed_lo, claimed_hi, across)[0]


def _unclaimed_by_half(c: npt.NDArray[np.float64], z: npt.NDArray[np.float64],
                       halves: tuple[float, ...], volume: Cuboid,
                       claimed_lo: npt.NDArray[np.float64], claimed_hi: npt.NDArray[np.float64],
                       across: int) -> list[npt.NDArray[np.bool_] | None]:
    """Per half-section: where such a line crosses `volume` and no claimed box (None: nowhere).

    The claimed boxes (known, dug, charged: hundreds late in an element run) are tested all at
    once: a place is claimed when some box holds it across and in depth, a count of the boxes
    doing both (one product of their two 0/1 tables), the same places as box after box. The
    half-sections are counted together over the rows and columns any of them crosses (c and z
    ascend, so those are one run each: slices); no other place is a hit either way.
    """
    h = np.array(halves, dtype=float)[:, None]  # (S, 1): each row c + half as for one section
    in_c = (c + h > volume.lo[across]) & (c - h < volume.hi[across])  # (S, across)
    in_z = (z + h > volume.lo[2]) & (z - h < volume.hi[2])  # (S, depth)
    live = (in_c.any(axis=1) & in_z.any(axis=1)).tolist()
    if not any(live):
        return [None] * len(halves)
    free: npt.NDArray[np.bool_] | None = None  # per section, the block's unclaimed places
    rows = cols = slice(0, 0)
    if len(claimed_lo):
        cs, zs = np.flatnonzero(in_c.any(axis=0)), np.flatnonzero(in_z.any(axis=0))
        rows, cols = slice(int(cs[0]), int(cs[-1]) + 1), slice(int(zs[0]), int(zs[-1]) + 1)
        c_sub, z_sub = c[rows], z[cols]
        box_c = (((c_sub + h)[:, None, :] > claimed_lo[None, :, across, None])
                 & ((c_sub - h)[:, None, :] < claimed_hi[None, :, across, None]))  # (S, boxes, c)
        box_z = (((z_sub + h)[:, None, :] > claimed_lo[None, :, 2, None])
                 & ((z_sub - h)[:, None, :] < claimed_hi[None, :, 2, None]))  # (S, boxes, z)
        free = (box_c.transpose(0, 2, 1).astype(float) @ box_z.astype(float)) == 0.0
    out: list[npt.NDArray[np.bool_] | None] = []
    for s, alive in enumerate(live):
        if not alive:
            out.append(None)
            continue
        hit = in_c[s][:, None] & in_z[s][None, :]
        if free is not None:
            hit[rows, cols] &= free[s]
        out.append(hit if hit.any() else None)
    return out
