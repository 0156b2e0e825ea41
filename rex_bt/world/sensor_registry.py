"""The sensor registry: each kind of scanner sensor, named once (issue 23).

A `SensorKindSpec` row holds a kind's data-sheet defaults (what a world file's `sensors:` entry
gets for each key it leaves out), what it answers to (the ideal materials and the realistic
response per material) and the three ways a kind differs from the others in the ground's
physics: the soil's attenuation weakens it, it reports the soil's clutter as false alarms, it
tells ferrous from non-ferrous. `SensorKind`, the world's defaults, `SEES_MATERIALS` and
`MATERIAL_RESPONSE` derive from it; a new kind is one row here and its name in `SensorKind`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Final, Literal

SensorKind = Literal["magnetometer", "radar", "sonar"]  # SENSORS' keys, for the type checker
_ANY_MATERIAL: Final = frozenset(
    {"steel", "cast_iron", "plastic", "concrete", "rock", "cable", "clay_tile", "wood"})


@dataclass(frozen=True)
class SensorKindSpec:
    """One kind of scanner sensor: its defaults, what it answers to, how the soil acts on it."""

    kind: SensorKind
    max_range_m: float  # default: deepest stand-off at which it reports anything [m]
    accuracy_m: float  # default: one-sigma position error at 1 m range [m]
    min_size_at_1m_m: float  # default: smallest cross-section seen at 1 m [m]
    sees: frozenset[str]  # ideal sensing: the materials it sees
    response: dict[str, float]  # realistic sensing: how strongly it answers to each material
    soil_loss: bool = False  # the soil's attenuation weakens it (two-way, per metre of range)
    false_alarms: bool = False  # the soil's clutter echoes show as objects it reports
    tells_ferrous: bool = False  # it says whether what it sees (or would see) is ferrous


# Defaults tuned so the paper's example behaves as section 3.3 says: the 4 in steel and cast-iron
# pipes at 2.5 ft and 4 ft are seen by magnetometer and radar, a 1 in pipe at 4 ft is missed by
# radar (needs 0.03 m x 1.3 m = 4 cm), and nothing is seen at 12 ft (> 2.5 m range). Radar's
# response: strong for metal, medium-strong for plastic and concrete, medium-low for cables
# (FHWA, GPR for underground utilities, table 1); the magnetometer answers to ferrous metal only.
SENSORS: Final[dict[str, SensorKindSpec]] = {s.kind: s for s in (
    SensorKindSpec("magnetometer", 2.5, 0.05, 0.02,
                   frozenset({"steel", "cast_iron"}), {"steel": 0.95, "cast_iron": 0.95},
                   tells_ferrous=True),
    SensorKindSpec("radar", 2.5, 0.03, 0.03, _ANY_MATERIAL,
                   {"steel": 0.95, "cast_iron": 0.95, "concrete": 0.85, "clay_tile": 0.8,
                    "plastic": 0.7, "cable": 0.6, "rock": 0.75, "wood": 0.5},
                   soil_loss=True, false_alarms=True),
    SensorKindSpec("sonar", 1.5, 0.04, 0.05,
                   frozenset({"steel", "cast_iron", "concrete", "rock", "clay_tile"}),
                   {"steel": 0.85, "cast_iron": 0.85, "concrete": 0.8, "rock": 0.8,
                    "clay_tile": 0.7}),
)}
SEES_MATERIALS: Final = {k: s.sees for k, s in SENSORS.items()}
MATERIAL_RESPONSE: Final = {k: s.response for k, s in SENSORS.items()}

