"""Tests of rex_bt.world.scenario: shipped worlds load into the schema dataclasses in SI."""

from pathlib import Path

import pytest

from rex_bt.errors import WorldFileError
from rex_bt.world.scenario import (
    DEFAULT_SENSORS,
    load_scenario,
    load_scenario_text,
)
from rex_bt.world.scenario_types import BuriedObject, Scenario, SensorSpec
from rex_bt.world.units import FT_M, IN_M

WORLDS = Path(__file__).resolve().parent.parent / "worlds"
MINIMAL = """
units: ft
site: {length_x: 5, width_y: 5, depth: 5}
objects:
  - {name: t, role: target, material: steel,
     two_point: {from: [0, 3, 4], to: [5, 3, 4], section: [4 in, 4 in]}}
"""


def _detects(
    sensor: SensorSpec, obj: BuriedObject, standoff_m: float, surface_z: float = 0.0
) -> bool:
    """Apply the documented detection rule from a head at the surface plus stand-off."""
    if sensor.kind == "magnetometer" and not obj.ferrous:
        return False
    range_m = standoff_m + surface_z - obj.bounds.hi[2]
    section = min(obj.bounds.size[i] for i in range(3) if obj.bounds.size[i] < 1.0)
    return range_m <= sensor.max_range_m and section >= sensor.min_size_at_1m_m * range_m


@pytest.fixture(scope="module")
def paper() -> Scenario:
    """Load the paper's example world once."""
    return load_scenario(WORLDS / "paper_example.yaml")


def test_paper_example_site_and_objects(paper: Scenario) -> None:
    """The paper example: a 5 ft cube, target along x at 4 ft, obstruction along y."""
    assert paper.site.length_x_m == pytest.approx(5 * FT_M)
    assert paper.site.depth_m == pytest.approx(5 * FT_M)
    target = paper.target
    assert target.name == "gas_main" and target.material == "steel" and target.carries_gas
    assert target.bounds.lo == pytest.approx((0.0, 3 * FT_M - 2 * IN_M, -4 * FT_M - 2 * IN_M))
    assert target.bounds.hi == pytest.approx((5 * FT_M, 3 * FT_M + 2 * IN_M, -4 * FT_M + 2 * IN_M))
    assert target.preplanned and target.map_uncertainty_m == pytest.approx(3 * IN_M)
    water = paper.objects[1]
    assert water.role == "obstruction" and water.material == "cast_iron" and not water.preplanned
    assert water.bounds.center == pytest.approx((2.5 * FT_M, 2.5 * FT_M, -2.5 * FT_M))
    assert water.bounds.size == pytest.approx((4 * IN_M, 5 * FT_M, 4 * IN_M))


def test_defaults_fill_a_minimal_world() -> None:
    """A minimal file gets the documented tools, truck, resolution and no faults."""
    s = load_scenario_text(MINIMAL, "min.yaml")
    assert s.name == "min"
    assert [k.kind for k in s.tools.scanner.sensors] == ["magnetometer", "radar", "sonar"]
    p = s.tools.primary
    assert (p.kind, p.reach_x_m, p.reach_y_m, p.reach_z_m, p.tolerance_m) == pytest.approx(
        ("auger", 12 * IN_M, 12 * IN_M, 6 * IN_M, 6 * IN_M)
    )
    q = s.tools.secondary
    assert q.kind == "air_knife" and q.reach_x_m == pytest.approx(4 * IN_M) and q.tolerance_m == 0
    assert s.tools.tool_change_s == 90.0
    assert (s.truck.x_m, s.truck.y_m, s.truck.yaw_rad) == pytest.approx((-0.9, 2.5 * FT_M, 0.0))
    assert s.soil_resolution_m == pytest.approx(IN_M)
    assert s.faults == ()


def test_sensor_defaults_match_the_paper(paper: Scenario) -> None:
    """Magnetometer and radar see both 4 in pipes of the paper; radar misses 1 in at 4 ft."""
    standoff = paper.tools.scanner.standoff_m
    for obj in paper.objects:
        assert _detects(DEFAULT_SENSORS["magnetometer"], obj, standoff)
        assert _detects(DEFAULT_SENSORS["radar"], obj, standoff)
    thin = load_scenario_text(MINIMAL.replace("[4 in, 4 in]", "[1 in, 1 in]"), "thin.yaml").target
    assert not _detects(DEFAULT_SENSORS["radar"], thin, standoff)


def test_nothing_detects_the_too_deep_target() -> None:
    """No default sensor reaches the 14 ft target of worlds/too_deep.yaml."""
    s = load_scenario(WORLDS / "too_deep.yaml")
    assert -s.target.bounds.center[2] == pytest.approx(14 * FT_M)
    assert not any(
        _detects(k, s.target, s.tools.scanner.standoff_m) for k in s.tools.scanner.sensors
    )


def test_plastic_target_is_not_ferrous_but_radar_sees_it() -> None:
    """The plastic target hides from the magnetometer and not from radar."""
    s = load_scenario(WORLDS / "plastic_target.yaml")
    standoff = s.tools.scanner.standoff_m
    assert not s.target.ferrous
    assert not _detects(DEFAULT_SENSORS["magnetometer"], s.target, standoff)
    assert _detects(DEFAULT_SENSORS["radar"], s.target, standoff)


@pytest.mark.parametrize("path", sorted(WORLDS.glob("*.yaml")), ids=lambda p: p.stem)
def test_every_shipped_world_loads(path: Path) -> None:
    """Each shipped world loads, has one target and keeps its objects inside the site depth."""
    s = load_scenario(path)
    assert sum(o.role == "target" for o in s.objects) == 1
    for o in s.objects:
        assert o.bounds.lo[2] >= -s.site.depth_m - 1e-9


def test_rex_field_target_fits_the_site() -> None:
    """The REX field target axis sits at 3.5 ft with soil below it in the 4 ft site."""
    s = load_scenario(WORLDS / "rex_field.yaml")
    assert (s.site.length_x_m, s.site.width_y_m) == pytest.approx((3 * FT_M, 4 * FT_M))
    assert -s.target.bounds.center[2] == pytest.approx(3.5 * FT_M)
    assert s.target.bounds.lo[2] > -s.site.depth_m


def test_faces_geometry_uses_depth_positive_down() -> None:
    """A faces object's min/max depth become z = -depth."""
    s = load_scenario(WORLDS / "rock_over_target.yaml")
    rock = next(o for o in s.objects if o.material == "rock")
    assert rock.bounds.lo[2] == pytest.approx(-3.5 * FT_M)
    assert rock.bounds.hi[2] == pytest.approx(-2.75 * FT_M)
    assert rock.bounds.hi[2] > s.target.bounds.hi[2]  # above the target


def test_faults_parse() -> None:
    """Fault strings become Fault records with SI times and details."""
    text = (
        MINIMAL
        + "faults: [stop@300s, person@120s-180s, gas@10 min, scanner_fault@0s:magnetometer]\n"
    )
    faults = load_scenario_text(text, "f.yaml").faults
    got = [(f.kind, f.at_s, f.until_s, f.detail) for f in faults]
    assert got == [
        ("stop", 300.0, None, ""),
        ("person", 120.0, 180.0, ""),
        ("gas", 600.0, None, ""),
        ("scanner_fault", 0.0, None, "magnetometer"),
    ]


def test_sensor_overrides_keep_other_defaults() -> None:
    """A sensor entry overriding one field keeps that kind's other defaults."""
    text = MINIMAL + "tools: {scanner: {sensors: [{kind: radar, max_range: 3 m}]}}\n"
    (radar,) = load_scenario_text(text, "s.yaml").tools.scanner.sensors
    assert radar.max_range_m == 3.0
    assert radar.min_size_at_1m_m == DEFAULT_SENSORS["radar"].min_size_at_1m_m


def test_units_free_file_with_explicit_units() -> None:
    """Without `units:`, every length carries its own unit and loads the same."""
    text = MINIMAL.replace("units: ft\n", "").replace(
        "5, width_y: 5, depth: 5", "5 ft, width_y: 60 in, depth: 1.524 m"
    )
    text = text.replace("[0, 3, 4], to: [5, 3, 4]", "[0, 3 ft, 4 ft], to: [5 ft, 3 ft, 4 ft]")
    assert load_scenario_text(text, "a.yaml").target == load_scenario_text(MINIMAL, "b.yaml").target


def test_error_carries_structured_fields() -> None:
    """WorldFileError exposes path, field, expected, found and line."""
    with pytest.raises(WorldFileError) as err:
        load_scenario_text(MINIMAL.replace("role: target", "role: targte"), "w.yaml")
    e = err.value
    assert (e.path, e.field, e.line) == ("w.yaml", "objects[0].role", 5)
    assert e.expected == "one of target, obstruction (did you mean 'target'?)"
    assert e.found == "'targte'"
