"""The sensor registry: one row per sensor kind, and the world's and the ground's tables from it."""

from __future__ import annotations

from typing import get_args

from rex_bt.world.scenario import DEFAULT_SENSORS, SENSOR_KINDS
from rex_bt.world.sensor_registry import SENSORS, SensorKind
from rex_bt.world.sensor_sheet import MATERIAL_RESPONSE, SEES_MATERIALS


def test_sensor_kind_names_exactly_the_registered_kinds() -> None:
    """The `SensorKind` Literal holds the registry's keys, in the world file's order."""
    assert get_args(SensorKind) == tuple(SENSORS) == SENSOR_KINDS


def test_the_world_defaults_and_the_data_sheet_derive_from_the_registry() -> None:
    """Each kind's world-file defaults and what it answers to are its registry row's."""
    for kind, row in SENSORS.items():
        spec = DEFAULT_SENSORS[kind]
        assert (spec.max_range_m, spec.accuracy_m, spec.min_size_at_1m_m) == (
            row.max_range_m, row.accuracy_m, row.min_size_at_1m_m)
        assert SEES_MATERIALS[kind] == row.sees and MATERIAL_RESPONSE[kind] == row.response


def test_a_kind_answers_realistically_to_what_it_sees_ideally() -> None:
    """Every material a kind sees on an ideal ground has a positive response, and no other."""
    for row in SENSORS.values():
        assert {m for m, r in row.response.items() if r > 0} == set(row.sees), row.kind


def test_one_kind_each_feels_the_soil_reports_clutter_and_tells_ferrous() -> None:
    """Radar alone is weakened by the soil and echoes clutter; the magnetometer tells ferrous."""
    assert [k for k, s in SENSORS.items() if s.soil_loss] == ["radar"]
    assert [k for k, s in SENSORS.items() if s.false_alarms] == ["radar"]
    assert [k for k, s in SENSORS.items() if s.tells_ferrous] == ["magnetometer"]
