"""The viewer's scene follows the world model (not the truth) and meshes the soil compactly."""

from __future__ import annotations

import numpy as np
import pytest

from rex_bt.machine import Machine
from rex_bt.record.events import Event
from rex_bt.run.config import RunConfig
from rex_bt.run.runner import PAPER_EXAMPLE, run_scenario
from rex_bt.sim.site import SimulatedSite
from rex_bt.viz.recorder import Recorder
from rex_bt.viz.soil_mesh import exposed_faces, faces_mesh
from rex_bt.viz.timeline import TimeMap
from rex_bt.world.geometry import Cuboid
from rex_bt.world.scenario import load_scenario


@pytest.fixture(scope="module")
def paper():  # type: ignore[no-untyped-def]
    """The paper's scenario, loaded once."""
    return load_scenario(PAPER_EXAMPLE)


def test_an_undetected_object_has_no_world_model_node_until_a_scan_finds_it(paper) -> None:  # type: ignore[no-untyped-def]
    """The water line is not on the map: no node before the scan, one after it (a real run)."""
    recorder = Recorder()
    seen_before_scan: list[bool] = []

    class Probe:
        def __call__(self, event: Event) -> None:
            if event.kind == "report" and event.data.get("kind") == "scan" and not seen_before_scan:
                seen_before_scan.append(
                    any(p.startswith("world_model/objects/found") for p in recorder.scene.nodes))

    probe = Probe()
    run_scenario(paper, RunConfig(strategy="volume"), listeners=[probe, recorder])
    assert seen_before_scan == [False]  # the probe hears the scan report before the recorder
    found = [p for p in recorder.scene.nodes if p.startswith("world_model/objects/found")]
    assert found, sorted(recorder.scene.nodes)
    assert recorder.sink.window.has(f"/meshcat/{found[0]}")
    assert "truth/objects/water_line" in recorder.scene.nodes  # the ghost was there all along
    assert "world_model/objects/water_line" not in recorder.scene.nodes


def test_world_model_nodes_come_only_from_world_model_events(paper) -> None:  # type: ignore[no-untyped-def]
    """Attaching draws truth, soil and robot; belief appears with its event and its envelope."""
    ground = SimulatedSite(paper, 0)
    recorder = Recorder()
    recorder.attach(scenario=paper, ground=ground, truth=ground, arm=Machine(paper.spec).arm)
    assert not [p for p in recorder.scene.nodes if p.startswith("world_model/")]
    assert {"truth/objects/gas_main", "truth/objects/water_line", "site/outline"} <= set(
        recorder.scene.nodes)
    box = Cuboid((0.0, 0.5, -1.3), (1.5, 0.6, -1.2))
    recorder(Event.of(5.0, 1, "world_model", {"change": "object_added", "name": "found_1",
                                             "role": "obstruction", "bounds": box.as_dict(),
                                             "uncertainty_m": 0.05}))
    assert {"world_model/objects/found_1", "world_model/envelopes/found_1"} <= set(
        recorder.scene.nodes)


def test_soil_mesh_is_a_few_rectangles_not_one_quad_per_cell() -> None:
    """An untouched 60^3 block meshes to its 6 faces; a pit adds only its walls."""
    solid = np.ones((60, 60, 60), dtype=bool)
    mesh = faces_mesh(exposed_faces(solid, solid), (0.0, 0.0, -1.5), 0.025)
    assert len(mesh.faces) == 12
    assert np.allclose(mesh.vertices.min(axis=0), (0.0, 0.0, -1.5))
    assert np.allclose(mesh.vertices.max(axis=0), (1.5, 1.5, 0.0))
    solid[10:30, 10:40, 40:] = False
    pit = faces_mesh(exposed_faces(solid, solid), (0.0, 0.0, -1.5), 0.025)
    assert len(pit.faces) <= 2 * 20  # 5 walls + floor + top face split around the pit


def test_time_map_is_increasing_and_shrinks_waits() -> None:
    """Motions play at MOTION_RATE; a 20-minute wait lasts at most MAX_WAIT_S."""
    tm = TimeMap.build([(10.0, 40.0), (1240.0, 1270.0)], 1300.0)
    assert all(b > a for a, b in zip(tm.anim_s, tm.anim_s[1:], strict=False))
    assert tm(1240.0) - tm(40.0) <= 1.5
    assert tm(40.0) - tm(10.0) == pytest.approx(10.0)


def test_a_truck_move_event_carries_the_drawn_truck_to_its_new_place(paper) -> None:  # type: ignore[no-untyped-def]
    """After `truck_move` the robot's nodes are posed about the new base, the arm stowed."""
    ground = SimulatedSite(paper, 0)
    recorder = Recorder()
    arm = Machine(paper.spec).arm
    recorder.attach(scenario=paper, ground=ground, truth=ground, arm=arm)
    robot = recorder.scene.robot
    assert robot is not None
    base = next(n.path for n in robot.nodes if n.link == "base_link")
    before = robot.poses(arm.q_stow)[base][:3, 3].copy()
    recorder(Event.of(50.0, 9, "truck_move", {"from_pose": [-0.9, 0.762, 0.0],
                                             "to_pose": [-0.9, 2.762, 0.0], "duration_s": 600.0,
                                             "reason": "r"}))
    after = robot.poses(arm.q_stow)[base][:3, 3]
    assert np.allclose(after - before, (0.0, 2.0, 0.0))
