"""Determinism and speed: same scenario, seed and commands give the same reports, bit for bit."""

from __future__ import annotations

from pathlib import Path

import pytest
from sim_fixtures import IN, paper_example

from rex_bt.interface import Command, Report, ScanCommand, WorkCommand, WorkPass
from rex_bt.sim import SimulatedSite
from rex_bt.world.geometry import Cuboid

ALL = ("magnetometer", "radar", "sonar")
WORLD = Path(__file__).resolve().parents[1] / "worlds" / "paper_example.yaml"


def session(seed: int) -> list[Report]:
    """Scan, cut a top slice, scan from its floor, air-knife along the target; the reports."""
    scenario = paper_example()
    site = SimulatedSite(scenario, seed)
    top = Cuboid((0.0, 0.0, -18 * IN), (60 * IN, 60 * IN, 0.0))
    trench = [
        Cuboid((x * IN, 30 * IN, -50 * IN), ((x + 4) * IN, 42 * IN, -18 * IN))
        for x in range(0, 60, 4)
    ]
    commands: list[Command] = [
        ScanCommand(scenario.site.bounds, ALL, 0.1, 20.0),
        WorkCommand("primary", "down", top, (WorkPass(top, 30.0),)),
        ScanCommand(scenario.site.bounds, ALL, -18 * IN + 0.1, 20.0),
        WorkCommand("secondary", "+x", trench[0], tuple(WorkPass(b, 7.0) for b in trench)),
    ]
    reports = []
    for command in commands:
        site.send(command)
        while (report := site.poll()) is None:
            site.advance(3.0)
        reports.append(report)
    return reports


def test_same_seed_same_reports() -> None:
    """Two runs with one seed agree exactly, scans and work alike."""
    assert session(3) == session(3)


def test_different_seed_changes_only_the_noise() -> None:
    """Another seed changes the scans' noise but not what the tools did."""
    a, b = session(3), session(4)
    assert a[0] != b[0] and a[2] != b[2]
    assert a[1] == b[1] and a[3] == b[3]


def test_fixture_matches_the_world_file() -> None:
    """The test fixture's objects are where worlds/paper_example.yaml puts them."""
    scenario_mod = pytest.importorskip("rex_bt.world.scenario")
    if not WORLD.exists():
        pytest.skip("worlds/paper_example.yaml not present")
    world = scenario_mod.load_scenario(WORLD)
    ours = sorted(paper_example().objects, key=lambda o: o.role)
    theirs = sorted(world.objects, key=lambda o: o.role)
    for a, b in zip(ours, theirs, strict=True):
        assert a.material == b.material
        assert a.bounds.lo == pytest.approx(b.bounds.lo) and a.bounds.hi == pytest.approx(
            b.bounds.hi
        )
    site = SimulatedSite(world, seed=0)
    assert site.soil.shape == (60, 60, 60)


def test_several_hundred_small_passes_complete() -> None:
    """Several hundred air-knife passes around the pipes all run and report back.

    (Their cost is measured in bench/, not asserted here.)
    """
    site = SimulatedSite(paper_example(), 0)
    boxes = [
        Cuboid((x * IN, y * IN, (z - 4) * IN), ((x + 4) * IN, (y + 4) * IN, z * IN))
        for z in (-28, -44)
        for x in range(0, 60, 4)
        for y in range(0, 60, 4)
    ]
    site.send(WorkCommand("secondary", "down", boxes[0], tuple(WorkPass(b, 1.0) for b in boxes)))
    site.advance(1e6)
    assert site.poll() is not None
