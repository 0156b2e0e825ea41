"""Truth metrics: volume shares, the target's exposure shell, the gas reading, tool faults."""

from __future__ import annotations

from dataclasses import replace

import pytest
from sim_fixtures import FT, IN, paper_example, pipe_along_x

from rex_bt.interface import WorkCommand, WorkPass, WorkReport
from rex_bt.sim import SimulatedSite
from rex_bt.sim.metrics import ExposureShell
from rex_bt.sim.truth import TrueObjects
from rex_bt.world.geometry import Cuboid
from rex_bt.world.scenario_types import BuriedObject, Fault


def test_shares_add_up_to_100() -> None:
    """Primary and secondary shares of the removed soil sum to 100 %."""
    site = SimulatedSite(paper_example(), 0)
    for tool, box in (
        ("primary", Cuboid((0.0, 0.0, -12 * IN), (60 * IN, 60 * IN, 0.0))),
        ("secondary", Cuboid((0.0, 0.0, -20 * IN), (20 * IN, 20 * IN, -12 * IN))),
    ):
        site.send(WorkCommand(tool, "down", box, (WorkPass(box, 1.0),)))  # type: ignore[arg-type]
        site.advance(1.0)
        site.poll()
    m = site.metrics()
    by_tool = m.removed_m3_by_tool
    secondary_pct = 100.0 * by_tool["secondary"] / (by_tool["primary"] + by_tool["secondary"])
    assert m.primary_pct + secondary_pct == pytest.approx(100.0)
    assert m.excavated_pct == pytest.approx(100.0 * (12 * 3600 + 8 * 400) / 60**3)


def test_shell_is_top_and_both_sides() -> None:
    """The paper target's shell is 4 + 4 + 4 cells per inch of its 60 in length."""
    scenario = paper_example()
    site = SimulatedSite(scenario, 0)
    assert site.exposure_shell.count == 12 * 60


def test_shell_excludes_cells_other_objects_fill() -> None:
    """A slab lying on the target removes its cells from the shell (they cannot be cleared)."""
    target = pipe_along_x("t", "target", "steel", y_m=3 * FT, depth_m=4 * FT)
    slab = BuriedObject(
        "slab",
        "obstruction",
        "concrete",
        Cuboid((0.0, 30 * IN, -46 * IN), (12 * IN, 42 * IN, -40 * IN)),
        preplanned=False,
        map_uncertainty_m=0.0,
    )
    site = SimulatedSite(paper_example(objects=(target, slab)), 0)
    truth = TrueObjects((target, slab))
    shell = ExposureShell(site.soil, target, truth.objects.index(target) + 1)
    assert shell.count == 12 * 60 - 4 * 12  # the top row under the slab's 12 in


def test_tool_fault_halts_the_command() -> None:
    """A primary fault at 2.5 s stops a 1 s-per-pass command after two passes, named in faults."""
    scenario = paper_example(faults=(Fault("primary_fault", 2.5, None, ""),))
    site = SimulatedSite(scenario, 0)
    boxes = [Cuboid((i * 6 * IN, 0.0, -6 * IN), ((i + 1) * 6 * IN, 6 * IN, 0.0)) for i in range(4)]
    site.send(WorkCommand("primary", "down", boxes[0], tuple(WorkPass(b, 1.0) for b in boxes)))
    site.advance(2.0)
    assert site.poll() is None
    site.advance(1.0)
    report = site.poll()
    assert isinstance(report, WorkReport)
    assert report.halted and report.passes_done == 2 and report.faults == ("primary_fault",)


def test_injected_gas_fault_reads_high() -> None:
    """A `gas` fault makes the gas reading jump above 1000 ppm from its time on."""
    site = SimulatedSite(paper_example(faults=(Fault("gas", 10.0, None, ""),)), 0)
    site.advance(5.0)
    assert site.metrics().gas_ppm == 0.0
    site.advance(10.0)
    assert site.metrics().gas_ppm > 1000.0


def test_truth_helpers() -> None:
    """Objects intersecting a box and box-to-object gaps are reported by name."""
    truth = TrueObjects(paper_example().objects)
    assert [o.name for o in truth.objects] == ["obstruction", "target"]
    box = Cuboid((0.0, 0.0, -12 * IN), (60 * IN, 60 * IN, 0.0))
    assert truth.intersecting(box) == ()
    assert truth.distances(box)["obstruction"] == pytest.approx(16 * IN)
    assert truth.intersecting(box.with_face(2, 0, -30 * IN))[0].name == "obstruction"
    assert replace(truth.objects[1]).ferrous
