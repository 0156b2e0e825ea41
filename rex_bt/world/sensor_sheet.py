"""The scanner's data sheet: what each sensor kind answers to, and how surely (issue 29).

One statement both sides read: the simulated ground draws its sensors' answers from it, and the
supervisor's strike-risk model (`knowledge/risk.py`) predicts from it what the scans may have
missed. What the ground itself is like (its true attenuation, clutter, bias) stays with the
ground; the supervisor is given the attenuation only as the site's survey states it.

Ideal sensing: a kind sees the materials of `SEES_MATERIALS` within its range, at least as thick
as its resolvable size. Realistic sensing: it answers with `detection_probability`, a material
response (how strongly this kind answers to the material at short range in low-loss soil) times
a soft size factor times, for radar, the soil's two-way loss against a dynamic range.
"""

from __future__ import annotations

import math

from rex_bt.world.scenario_types import SensorSpec
from rex_bt.world.sensor_registry import MATERIAL_RESPONSE, SEES_MATERIALS, SENSORS

# what each kind answers to: the sensor registry's (rex_bt.world.sensor_registry)
RADAR_MARGIN_DB = 30.0  # two-way soil loss at which radar detects half of what it otherwise would
RADAR_MARGIN_WIDTH_DB = 4.0  # how sharply detection falls off around that loss
SIZE_KNEE = 0.8  # cross-section / resolvable size at which half of the objects are seen
SIZE_WIDTH = 0.1


def _logistic(x: float) -> float:
    return 1.0 / (1.0 + math.exp(-max(min(x, 50.0), -50.0)))


def ideal_sees(spec: SensorSpec, material: str, section_m: float, range_m: float) -> bool:
    """Whether an ideal sensor sees an object of `material` and cross-section at this range."""
    return (material in SEES_MATERIALS[spec.kind] and range_m <= spec.max_range_m
            and section_m >= spec.min_size_at_1m_m * range_m)


def detection_probability(
    spec: SensorSpec, material: str, section_m: float, range_m: float,
    attenuation_db_per_m: float, response: float | None = None,
) -> float:
    """The chance this sensor reports an object of `material` and cross-section at this range."""
    if range_m > spec.max_range_m:
        return 0.0
    base = MATERIAL_RESPONSE[spec.kind].get(material, 0.0) if response is None else response
    size = _logistic((section_m / (spec.min_size_at_1m_m * range_m) - SIZE_KNEE) / SIZE_WIDTH) \
        if spec.min_size_at_1m_m > 0 else 1.0
    soil = 1.0
    if SENSORS[spec.kind].soil_loss:
        loss_db = 2.0 * attenuation_db_per_m * range_m
        soil = _logistic((RADAR_MARGIN_DB - loss_db) / RADAR_MARGIN_WIDTH_DB)
    return base * size * soil
