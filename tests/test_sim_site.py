"""The simulated site behind the Ground interface: work passes, scans, timing, halt, metrics."""

from __future__ import annotations

import pytest
from sim_fixtures import FT, IN, paper_example

from rex_bt.interface import (
    ScanCommand,
    ScanReport,
    TimedMotion,
    WorkCommand,
    WorkPass,
    WorkReport,
)
from rex_bt.sim import SimulatedSite, SimulationError
from rex_bt.world.geometry import Cuboid

SENSORS = ("magnetometer", "radar", "sonar")


def work(tool: str, *boxes: Cuboid, duration_s: float = 1.0) -> WorkCommand:
    """Build a work command with one pass per box."""
    return WorkCommand(
        tool=tool,  # type: ignore[arg-type]
        heading="down",
        volume=boxes[0],
        passes=tuple(WorkPass(b, duration_s) for b in boxes),
    )


def run(site: SimulatedSite, command: WorkCommand | ScanCommand, dt_s: float = 1e6) -> object:
    """Send, advance, poll."""
    site.send(command)
    site.advance(dt_s)
    report = site.poll()
    assert report is not None
    return report


TARGET_Y = (34 * IN, 38 * IN)  # the target's faces
TARGET_Z = (-50 * IN, -46 * IN)


def test_primary_pass_through_the_pipe_is_a_strike() -> None:
    """A primary pass through the target is a destructive contact and leaves the pipe's cells."""
    site = SimulatedSite(paper_example(), seed=0)
    box = Cuboid((0.0, 30 * IN, -54 * IN), (12 * IN, 42 * IN, -42 * IN))
    report = run(site, work("primary", box))
    assert isinstance(report, WorkReport)
    assert len(report.contacts) == 1
    contact = report.contacts[0]
    assert contact.destructive and contact.tool == "primary"
    expected = Cuboid((0.0, TARGET_Y[0], TARGET_Z[0]), (12 * IN, TARGET_Y[1], TARGET_Z[1]))
    assert contact.region.lo == pytest.approx(expected.lo)
    assert contact.region.hi == pytest.approx(expected.hi)
    assert report.removed_m3 == (12 * 12 * 12 - 16 * 12) * site.soil.cell_volume_m3
    m = site.metrics()
    assert m.strikes == 1 and m.strikes_by_object == {"obstruction": 0, "target": 1}
    assert m.min_primary_clearance_m == 0.0
    assert (site.soil.object_id > 0).sum() == 2 * 16 * 60


def test_secondary_touch_is_contact_not_strike() -> None:
    """The air knife touching the pipe is a non-destructive contact and no strike."""
    site = SimulatedSite(paper_example(), seed=0)
    box = Cuboid((0.0, 30 * IN, -54 * IN), (12 * IN, 42 * IN, -42 * IN))
    report = run(site, work("secondary", box))
    assert isinstance(report, WorkReport)
    assert [c.destructive for c in report.contacts] == [False]
    assert site.metrics().strikes == 0
    assert site.metrics().min_primary_clearance_m == float("inf")


def test_clearance_tracks_primary_passes() -> None:
    """Min primary clearance is the box-to-box gap of the closest primary pass."""
    site = SimulatedSite(paper_example(), seed=0)
    run(site, work("primary", Cuboid((0.0, 0.0, -12 * IN), (60 * IN, 60 * IN, 0.0))))
    # the obstruction's top is 28 in down, the slice's floor 12 in down
    assert site.metrics().min_primary_clearance_m == pytest.approx(16 * IN)
    assert site.metrics().strikes == 0


def test_exposure_reports_full_cross_section() -> None:
    """Clearing a pipe segment's top and both sides reports its full cross-section there."""
    site = SimulatedSite(paper_example(), seed=0)
    box = Cuboid((6 * IN, 30 * IN, -50 * IN), (18 * IN, 42 * IN, -40 * IN))
    report = run(site, work("secondary", box))
    assert isinstance(report, WorkReport)
    (exposed,) = report.exposed
    assert exposed.source == "exposure"
    assert exposed.uncertainty_m == pytest.approx(0.5 * IN)
    lo, hi = exposed.bounds.lo, exposed.bounds.hi
    assert (lo[1], hi[1]) == pytest.approx(TARGET_Y)
    assert (lo[2], hi[2]) == pytest.approx(TARGET_Z)
    assert (lo[0], hi[0]) == pytest.approx((6 * IN, 18 * IN))


def test_exposure_merges_per_object_per_command() -> None:
    """Two passes along the pipe give one exposure detection spanning both."""
    site = SimulatedSite(paper_example(), seed=0)
    a = Cuboid((0.0, 30 * IN, -50 * IN), (12 * IN, 42 * IN, -40 * IN))
    b = Cuboid((12 * IN, 30 * IN, -50 * IN), (24 * IN, 42 * IN, -40 * IN))
    report = run(site, work("secondary", a, b))
    assert isinstance(report, WorkReport)
    (exposed,) = report.exposed
    assert (exposed.bounds.lo[0], exposed.bounds.hi[0]) == pytest.approx((0.0, 24 * IN))


def clear_around_target(site: SimulatedSite) -> None:
    """Clear everything above the target's floor, leaving objects, in 12 in secondary blocks."""
    boxes = [
        Cuboid((x * IN, y * IN, -50 * IN), ((x + 12) * IN, (y + 12) * IN, 0.0))
        for x in range(0, 60, 12)
        for y in range(0, 60, 12)
    ]
    run(site, work("secondary", *boxes))


def test_exposure_shell_reaches_100() -> None:
    """Clearing around and under the obstruction down to the target's floor exposes it fully."""
    site = SimulatedSite(paper_example(), seed=0)
    assert site.metrics().target_exposed_pct == 0.0
    clear_around_target(site)
    m = site.metrics()
    assert m.target_exposed_pct == 100.0
    assert m.primary_pct == 0.0
    assert 0 < m.excavated_pct < 100


def test_incremental_advance_equals_one_big_advance() -> None:
    """advance(2) + advance(3) completes the same passes and reports the same as advance(5)."""
    boxes = [Cuboid((i * 6 * IN, 0.0, -6 * IN), ((i + 1) * 6 * IN, 6 * IN, 0.0)) for i in range(5)]
    cmd = work("primary", *boxes, duration_s=1.25)
    one, two = SimulatedSite(paper_example(), 0), SimulatedSite(paper_example(), 0)
    one.send(cmd)
    one.advance(5.0)
    two.send(cmd)
    two.advance(2.0)
    assert two.poll() is None
    two.advance(3.0)
    assert one.poll() == two.poll()
    assert (one.soil.removed_by == two.soil.removed_by).all()


def test_passes_complete_in_order_and_report_once() -> None:
    """No report until every pass is done; the report comes once."""
    boxes = [Cuboid((i * 6 * IN, 0.0, -6 * IN), ((i + 1) * 6 * IN, 6 * IN, 0.0)) for i in range(3)]
    site = SimulatedSite(paper_example(), 0)
    site.send(work("primary", *boxes, duration_s=2.0))
    site.advance(3.0)
    assert site.poll() is None
    assert site.metrics().removed_m3_by_tool["primary"] == 6 * 6 * 6 * site.soil.cell_volume_m3
    site.advance(3.0)
    report = site.poll()
    assert isinstance(report, WorkReport) and report.passes_done == 3 and not report.halted
    assert site.poll() is None


def test_halt_stops_mid_command() -> None:
    """Halting after two of four passes reports two done, halted, and removes no more soil."""
    boxes = [Cuboid((i * 6 * IN, 0.0, -6 * IN), ((i + 1) * 6 * IN, 6 * IN, 0.0)) for i in range(4)]
    site = SimulatedSite(paper_example(), 0)
    site.send(work("primary", *boxes, duration_s=1.0))
    site.advance(2.5)
    site.halt()
    report = site.poll()
    assert isinstance(report, WorkReport)
    assert report.halted and report.passes_done == 2
    assert report.removed_m3 == 2 * 216 * site.soil.cell_volume_m3
    site.advance(10.0)
    assert site.soil.excavated_m3 == report.removed_m3


def test_one_command_at_a_time() -> None:
    """Sending while a command runs, or before its report is read, is a clear error."""
    site = SimulatedSite(paper_example(), 0)
    cmd = work("primary", Cuboid((0.0, 0.0, -6 * IN), (6 * IN, 6 * IN, 0.0)))
    site.send(cmd)
    with pytest.raises(SimulationError, match="WorkCommand is still running"):
        site.send(cmd)
    site.advance(1.0)
    with pytest.raises(SimulationError, match="has not been polled"):
        site.send(cmd)


def test_scan_reports_after_its_duration() -> None:
    """A scan reports only once its sweep time has elapsed, and sees both pipes from the surface."""
    site = SimulatedSite(paper_example(), 0)
    site.send(ScanCommand(site.scenario.site.bounds, SENSORS, sensor_z_m=0.1, duration_s=30.0))
    site.advance(29.0)
    assert site.poll() is None
    site.advance(1.0)
    report = site.poll()
    assert isinstance(report, ScanReport)
    assert len(report.detections) == 2
    assert all(d.ferrous for d in report.detections)


def test_strike_on_gas_line_raises_gas() -> None:
    """Striking a gas-carrying pipe sends the gas reading above 1000 ppm and it decays slowly."""
    from dataclasses import replace

    scenario = paper_example()
    gas_target = replace(scenario.objects[0], carries_gas=True)
    site = SimulatedSite(replace(scenario, objects=(gas_target, scenario.objects[1])), 0)
    assert site.metrics().gas_ppm == 0.0
    box = Cuboid((0.0, 30 * IN, -54 * IN), (12 * IN, 42 * IN, -42 * IN))
    report = run(site, work("primary", box), dt_s=1.0)
    assert isinstance(report, WorkReport) and "gas_leak" in report.faults
    first = site.metrics().gas_ppm
    assert first > 1000.0
    site.advance(60.0)
    assert 1000.0 < site.metrics().gas_ppm < first


def test_true_bounds_by_name() -> None:
    """The truth is available by name for end-of-run checks."""
    site = SimulatedSite(paper_example(), 0)
    bounds = site.true_object_bounds()
    assert set(bounds) == {"obstruction", "target"}
    assert bounds["target"].hi[2] == pytest.approx(-46 * IN)
    assert bounds["obstruction"].lo[0] == pytest.approx(2.5 * FT - 2 * IN)


def test_scanner_cannot_dig() -> None:
    """A work command for the scanner is refused with the tools that can dig."""
    site = SimulatedSite(paper_example(), 0)
    box = Cuboid((0.0, 0.0, -6 * IN), (6 * IN, 6 * IN, 0.0))
    with pytest.raises(
        SimulationError,
        match=r"work needs an excavating tool on the truck \(primary, secondary\), got 'scanner'",
    ):
        site.send(work("scanner", box))


def test_the_joints_follow_a_free_move_between_commands() -> None:
    """A free move (a stow) drives the joints: halfway in time they are between its ends."""
    site = SimulatedSite(paper_example(), 0)
    start, end = (0.0, 0.0, 0.0), (1.0, -0.5, 0.2)
    site.move(TimedMotion("primary", 2.0, (0.0, 2.0), (start, end)))
    site.advance(1.0)
    state = site.joint_state()
    assert state is not None and state.q == pytest.approx((0.5, -0.25, 0.1))
    site.advance(5.0)
    state = site.joint_state()
    assert state is not None and state.q == pytest.approx(end)  # held at its end


def test_no_free_move_while_a_command_runs() -> None:
    """The arm moves freely only between commands: a move during work is a clear error."""
    site = SimulatedSite(paper_example(), 0)
    site.send(work("primary", Cuboid((0.0, 0.0, -6 * IN), (6 * IN, 6 * IN, 0.0))))
    with pytest.raises(SimulationError, match="cannot move freely: a WorkCommand"):
        site.move(TimedMotion("primary", 1.0, (0.0,), ((0.0,),)))
