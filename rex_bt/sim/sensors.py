"""Scanner sensor models: what each sensor kind sees, how far, how small, how precisely.

Every sensor follows its `SensorSpec`: at range r [m] (sensor array height minus the object's top
face) it sees an object only if r <= `max_range_m` and the object's cross-section (the middle of its
three edge lengths, so a pipe's diameter) is at least `min_size_at_1m_m * r`; the six faces it
reports are off by Gaussian noise of sigma `accuracy_m * r`, clipped to 3 sigma, and the detection's
`uncertainty_m` is that 3 sigma, so the truth always lies within the reported box grown by it.
An object wholly above the array is not seen (it looks down); one straddling it is at range
`MIN_RANGE_M`. Which materials a kind sees is physics, fixed here:

- magnetometer: ferrous only (steel, cast iron);
- radar: any dielectric contrast with soil, i.e. every listed material;
- sonar: acoustically hard materials (metals, concrete, rock, clay tile), not plastic, wood, cable.

That is the `ideal` ground. Under `ground: {sensing: realistic}` the sensors miss, report clutter
and are wrong in ways their reported uncertainty does not cover (`rex_bt.sim.realistic`).
"""

from __future__ import annotations

import zlib
from dataclasses import dataclass

import numpy as np

from rex_bt.interface import Detection, ScanCommand
from rex_bt.sim import realistic
from rex_bt.world.geometry import Cuboid
from rex_bt.world.scenario_types import BuriedObject, GroundPhysics, SensorSpec
from rex_bt.world.sensor_registry import SENSORS
from rex_bt.world.sensor_sheet import SEES_MATERIALS, ideal_sees

MIN_RANGE_M = 0.05  # the array never sits closer than this to what it senses
NOISE_CLIP_SIGMA = 3.0
_HUGE_M = 1e9


@dataclass(frozen=True)
class Sighting:
    """One sensor's view of one object before fusion."""

    kind: str
    bounds: Cuboid
    sigma_m: float


def footprint_part(obj: BuriedObject, domain: Cuboid) -> Cuboid | None:
    """Return the part of `obj` under `domain`'s x/y footprint (any depth), or None."""
    column = Cuboid((domain.lo[0], domain.lo[1], -_HUGE_M), (domain.hi[0], domain.hi[1], _HUGE_M))
    return obj.bounds.intersection(column)


def range_m(part: Cuboid, sensor_z_m: float) -> float:
    """Stand-off from the sensor array down to the object's top face [m]."""
    return max(sensor_z_m - part.hi[2], MIN_RANGE_M)


def cross_section_m(part: Cuboid) -> float:
    """Return the middle edge length [m]: a pipe's width, a slab's smaller plan edge."""
    return sorted(part.size)[1]


def can_see(spec: SensorSpec, obj: BuriedObject, part: Cuboid, sensor_z_m: float) -> bool:
    """Tell whether this sensor detects `part` of `obj` from `sensor_z_m`."""
    if obj.material not in SEES_MATERIALS[spec.kind] or part.lo[2] >= sensor_z_m:
        return False  # the array looks down: not this material, or wholly above the array
    return ideal_sees(spec, obj.material, cross_section_m(part), range_m(part, sensor_z_m))


def sighting_rng(seed: int, obj: BuriedObject, kind: str, sensor_z_m: float) -> np.random.Generator:
    """The noise of one sensor's reading of one object from one height.

    It depends on what is sensed and from where, not on how the scanned area was tiled, so a
    site scanned in one sweep or in many tiles gives the same readings (the strategies must
    produce the same excavation).
    """
    key = [
        seed,
        zlib.crc32(obj.name.encode()),
        zlib.crc32(kind.encode()),
        round(sensor_z_m * 1000.0) & 0xFFFFFFFF,
    ]
    return np.random.default_rng(key)


def observe(
    spec: SensorSpec, obj: BuriedObject, part: Cuboid, sensor_z_m: float, seed: int
) -> Sighting:
    """Perturb the object's six faces by this sensor's range-scaled noise, seen within `part`."""
    sigma = spec.accuracy_m * range_m(part, sensor_z_m)
    bound = NOISE_CLIP_SIGMA * sigma
    rng = sighting_rng(seed, obj, spec.kind, sensor_z_m)
    noise = np.clip(rng.normal(0.0, 1.0, 6) * sigma, -bound, bound)
    return Sighting(spec.kind, reported_box(obj, part, noise), sigma)


def observe_realistic(
    spec: SensorSpec, obj: BuriedObject, part: Cuboid, sensor_z_m: float, seed: int,
    physics: GroundPhysics, response: float | None = None,
) -> Sighting | None:
    """A realistic reading: maybe none at all, else faces off by heavy-tailed noise and bias."""
    r = range_m(part, sensor_z_m)
    if part.lo[2] >= sensor_z_m:
        return None  # wholly above the array
    p = realistic.detection_probability(spec, obj.material, cross_section_m(part), r, physics,
                                        response)
    if not realistic.detected(seed, obj.name, spec.kind, sensor_z_m, p):
        return None
    sigma = spec.accuracy_m * r
    noise = realistic.face_errors(seed, obj.name, spec.kind, sensor_z_m, sigma, physics)
    return Sighting(spec.kind, reported_box(obj, part, noise), sigma)


def reported_box(obj: BuriedObject, part: Cuboid, noise: np.ndarray) -> Cuboid:
    """The object's faces moved by `noise` (lo x, y, z, hi x, y, z), cut to the scanned part."""
    whole = obj.bounds
    lo = np.array(whole.lo) + noise[:3]
    hi = np.array(whole.hi) + noise[3:]
    # only the part under the scanned footprint is reported (the array sees no further)
    for axis in (0, 1):
        if part.lo[axis] > whole.lo[axis]:
            lo[axis] = max(lo[axis], part.lo[axis])
        if part.hi[axis] < whole.hi[axis]:
            hi[axis] = min(hi[axis], part.hi[axis])
    mid = 0.5 * (lo + hi)
    # Noise may cross two faces of a thin object; collapse them rather than build an invalid box.
    lo, hi = np.minimum(lo, mid), np.maximum(hi, mid)
    return Cuboid(
        (float(lo[0]), float(lo[1]), float(lo[2])), (float(hi[0]), float(hi[1]), float(hi[2]))
    )


def fuse(sightings: list[Sighting], ferrous: bool | None, scanned: Cuboid | None = None
         ) -> Detection:
    """Fuse one object's sightings: the most precise box wins (keeps the 3-sigma bound)."""
    best = min(sightings, key=lambda s: s.sigma_m)
    return Detection(
        bounds=best.bounds,
        uncertainty_m=NOISE_CLIP_SIGMA * best.sigma_m,
        source=best.kind,
        ferrous=ferrous,
        scanned=scanned,
    )


def detect(
    objects: tuple[BuriedObject, ...],
    sensors: tuple[SensorSpec, ...],
    command: ScanCommand,
    seed: int,
    physics: GroundPhysics | None = None,
    clutter: tuple[BuriedObject, ...] = (),
) -> tuple[Detection, ...]:
    """Detect `objects` (in the given order) with the working `sensors`, fused per object."""
    return tuple(d for _, d in detect_named(objects, sensors, command, seed, physics, clutter))


def detect_named(
    objects: tuple[BuriedObject, ...],
    sensors: tuple[SensorSpec, ...],
    command: ScanCommand,
    seed: int,
    physics: GroundPhysics | None = None,
    clutter: tuple[BuriedObject, ...] = (),
) -> tuple[tuple[str, Detection], ...]:
    """Each detection with the name of what caused it (a true object, or a clutter echo)."""
    ordered = sorted(sensors, key=lambda s: s.kind)
    real = physics is not None and physics.sensing == "realistic"
    out: list[tuple[str, Detection]] = []
    for obj in objects + (clutter if real else ()):
        part = footprint_part(obj, command.domain)
        if part is None:
            continue
        echo = obj in clutter
        sightings: list[Sighting] = []
        ferrous: bool | None = None
        for spec in ordered:
            if real and physics is not None:
                if echo and not SENSORS[spec.kind].false_alarms:
                    continue  # clutter echoes are radar's false alarms
                response = realistic.CLUTTER_RESPONSE if echo else None
                seen = observe_realistic(spec, obj, part, command.sensor_z_m, seed, physics,
                                         response)
                if seen is not None:
                    sightings.append(seen)
                    ferrous = True if SENSORS[spec.kind].tells_ferrous else ferrous
                    continue
            elif can_see(spec, obj, part, command.sensor_z_m):
                sightings.append(observe(spec, obj, part, command.sensor_z_m, seed))
                if SENSORS[spec.kind].tells_ferrous:
                    ferrous = True
                continue
            if SENSORS[spec.kind].tells_ferrous and not obj.ferrous:
                # A working magnetometer that would see a ferrous object here says "not ferrous".
                r = range_m(part, command.sensor_z_m)
                if r <= spec.max_range_m and cross_section_m(part) >= spec.min_size_at_1m_m * r:
                    ferrous = False
        if sightings:
            out.append((obj.name, fuse(sightings, ferrous, command.domain)))
    return tuple(out)
