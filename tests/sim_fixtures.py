"""Scenarios for the simulator tests, built from the dataclasses (the paper's example, section 3.3).

Depths are to the object's centre line: the target's centre is 4 ft down at y = 3 ft, the
obstruction's 2.5 ft down at x = 2.5 ft; both 4 in square, running the site's whole length.
"""

from __future__ import annotations

from dataclasses import replace

from rex_bt.world.geometry import Cuboid
from rex_bt.world.scenario_types import (
    BuriedObject,
    ExcavatorSpec,
    Fault,
    Material,
    Role,
    ScannerSpec,
    Scenario,
    SensorSpec,
    Site,
    Tools,
    Truck,
)

FT = 0.3048
IN = 0.0254
SITE_FT = 5.0


def pipe_along_x(
    name: str,
    role: Role,
    material: Material,
    y_m: float,
    depth_m: float,
    side_m: float = 4 * IN,
    length_m: float = SITE_FT * FT,
) -> BuriedObject:
    """Build a square pipe the site's length along x, centred at (y_m, -depth_m)."""
    h = side_m / 2
    return BuriedObject(
        name,
        role,
        material,
        Cuboid((0.0, y_m - h, -depth_m - h), (length_m, y_m + h, -depth_m + h)),
        preplanned=role == "target",
        map_uncertainty_m=2 * IN if role == "target" else 0.0,
    )


def pipe_along_y(
    name: str,
    role: Role,
    material: Material,
    x_m: float,
    depth_m: float,
    side_m: float = 4 * IN,
    length_m: float = SITE_FT * FT,
) -> BuriedObject:
    """Build a square pipe the site's width along y, centred at (x_m, -depth_m)."""
    h = side_m / 2
    return BuriedObject(
        name,
        role,
        material,
        Cuboid((x_m - h, 0.0, -depth_m - h), (x_m + h, length_m, -depth_m + h)),
        preplanned=False,
        map_uncertainty_m=0.0,
    )


def sensors() -> tuple[SensorSpec, ...]:
    """Return the loader's default sensors (rex_bt/world/scenario.py), copied to stand alone."""
    return (
        SensorSpec("magnetometer", max_range_m=2.5, accuracy_m=0.05, min_size_at_1m_m=0.02),
        SensorSpec("radar", max_range_m=2.5, accuracy_m=0.03, min_size_at_1m_m=0.03),
        SensorSpec("sonar", max_range_m=1.5, accuracy_m=0.04, min_size_at_1m_m=0.05),
    )


def paper_example(
    objects: tuple[BuriedObject, ...] | None = None,
    faults: tuple[Fault, ...] = (),
    depth_ft: float = SITE_FT,
) -> Scenario:
    """Build the 5 ft cube site with the steel target and the cast-iron obstruction above it."""
    if objects is None:
        objects = (
            pipe_along_x("target", "target", "steel", y_m=3 * FT, depth_m=4 * FT),
            pipe_along_y("obstruction", "obstruction", "cast_iron", x_m=2.5 * FT, depth_m=2.5 * FT),
        )
    tools = Tools(
        scanner=ScannerSpec(
            sensors(), head_x_m=0.3, head_y_m=0.3, standoff_m=0.1, sweep_speed_m_s=0.2
        ),
        primary=ExcavatorSpec("auger", 0.3, 0.3, 0.3, rate_m3_s=0.01, tolerance_m=6 * IN),
        secondary=ExcavatorSpec("air_knife", 0.15, 0.15, 0.15, rate_m3_s=0.001, tolerance_m=0.0),
        tool_change_s=60.0,
    )
    site = Site(SITE_FT * FT, SITE_FT * FT, depth_ft * FT)
    return Scenario(
        "paper_example",
        "tests/sim_fixtures.py",
        site,
        tools,
        Truck(0.0, -1.0, 0.0),
        objects,
        faults=faults,
    )


def with_objects(scenario: Scenario, *objects: BuriedObject) -> Scenario:
    """Return the same site with other objects (one must be the target)."""
    return replace(scenario, objects=objects)
