"""`rex run --mcap`: every topic decodes with its schema and holds what the run's log holds."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from rex_bt.cli import main
from rex_bt.record.event_kinds import HaltEvent, MotionEvent, StepEvent, TickEvent, TreeStatusEvent
from rex_bt.viz.mcap_read import MCAP_MAGIC, read_run_log
from rex_bt.viz.mcap_scene import ns_of
from rex_bt.viz.mcap_topics import JSON_SCHEMAS, SCENES
from rex_bt.viz.scene import soil_chunks
from rex_bt.viz.soil_mesh import exposed_faces, faces_mesh
from tests.mcap_fixtures import Recorded, decode_mcap, record_paper_run

REPO = Path(__file__).resolve().parents[1]
OWN_TOPICS = {"step", "tick", "tree_status", "tree_shape"}  # the kinds not on /rex/events


@pytest.fixture(scope="module")
def recorded(tmp_path_factory: pytest.TempPathFactory) -> Recorded:
    """The paper's example, recorded as a log and as MCAP."""
    return record_paper_run(tmp_path_factory.mktemp("mcap"))


def test_every_topic_is_written_and_decodes_with_its_schema(recorded: Recorded) -> None:
    """Each topic has messages: Foxglove's under foxglove.* schemas, the rest checked JSON."""
    counts = recorded.counts()
    topics = {"/tf", "/rex/joint_states", "/rex/steps", "/rex/events", *JSON_SCHEMAS,
              *(f"/rex/scene/{name}" for name in SCENES)}
    assert set(counts) == topics and all(n > 0 for n in counts.values())
    schemas = {m.topic: m.schema for m in recorded.messages}
    assert schemas["/tf"] == "foxglove.FrameTransforms"
    assert schemas["/rex/joint_states"] == "foxglove.JointStates"
    assert schemas["/rex/steps"] == schemas["/rex/events"] == "foxglove.Log"
    assert all(schemas[f"/rex/scene/{n}"] == "foxglove.SceneUpdate" for n in SCENES)
    assert all(schemas[t] == JSON_SCHEMAS[t][0] for t in JSON_SCHEMAS)


def test_the_record_topic_is_the_log_line_for_line(recorded: Recorded) -> None:
    """/rex/record holds the JSON-lines log's lines, byte for byte, in order."""
    lines = recorded.log_path.read_bytes().decode().splitlines()
    assert [m.value for m in recorded.on("/rex/record")] == [json.loads(x) for x in lines]


def test_steps_are_log_messages_at_the_steps_times(recorded: Recorded) -> None:
    """/rex/steps: one Info line per step of the log, at its time, naming reason and rule."""
    steps = [e for e in recorded.log.events if isinstance(e.payload, StepEvent)]
    messages = recorded.on("/rex/steps")
    assert len(messages) == len(steps) == len(recorded.result.steps)
    for m, e in zip(messages, steps, strict=True):
        step = e.payload
        assert isinstance(step, StepEvent)
        assert m.log_time_ns == ns_of(e.t_s)
        assert m.value.timestamp.ToNanoseconds() == ns_of(e.t_s)
        assert m.value.level == 2 and m.value.name == "rex.step"  # Info
        for part in (f"{step.n}.", step.activity, step.region, step.reason, step.rule):
            assert part in m.value.message


def test_every_other_event_is_one_log_message_in_order(recorded: Recorded) -> None:
    """/rex/events: each event of the log but steps, ticks and the tree's status, same times."""
    events = [e for e in recorded.log.events if e.kind not in OWN_TOPICS]
    messages = recorded.on("/rex/events")
    assert [(m.value.name, m.log_time_ns) for m in messages] == [
        (f"rex.{e.kind}", ns_of(e.t_s)) for e in events]
    outcome = next(m.value for m in messages if m.value.name == "rex.outcome")
    assert outcome.level == 2 and "exposed" in outcome.message


def test_the_tree_topic_has_each_ticks_status(recorded: Recorded) -> None:
    """/rex/tree: per tick of the log its root status, tip and counts, and the nodes' letters."""
    ticks = recorded.on("/rex/tree")
    letters, expected = "", []
    for e in recorded.log.events:
        if isinstance(e.payload, TreeStatusEvent):
            letters = e.payload.status
            expected[-1]["nodes"] = letters  # the status follows its tick's tick event
        elif isinstance(e.payload, TickEvent):
            expected.append({"tick": e.tick, "t_s": e.t_s, "status": e.payload.status,
                             "tip": e.payload.tip, "clips": e.payload.clips,
                             "passed": e.payload.passed, "nodes": letters})
    assert len(ticks) == len(expected) > 100
    for m, want in zip(ticks, expected, strict=True):
        assert {k: m.value[k] for k in want} == want
        assert m.log_time_ns == ns_of(want["t_s"])  # type: ignore[arg-type]


def test_the_arm_moves_through_every_motion_sample(recorded: Recorded) -> None:
    """/tf and /rex/joint_states: the stowed arm, then each sample of each motion, at its time."""
    motions = [e.payload for e in recorded.log.events if isinstance(e.payload, MotionEvent)]
    samples = [(m.t0_s + dt, q) for m in motions for dt, q in
               zip(m.motion.times_s, m.motion.q, strict=True)]
    joints = recorded.on("/rex/joint_states")
    frames = recorded.on("/tf")
    assert len(joints) == len(frames) == 1 + len(samples)
    for m, (t, q) in zip(joints[1:], samples, strict=True):
        assert m.log_time_ns == ns_of(t)
        assert np.allclose([j.position for j in m.value.joints], q, atol=1e-9)
    tf = frames[-1].value.transforms
    assert tf[0].parent_frame_id == "site"
    assert [t.parent_frame_id for t in tf[1:]] == [t.child_frame_id for t in tf[:-1]]


def test_the_final_soil_is_the_grounds(recorded: Recorded) -> None:
    """The soil columns left after the last update mesh the ground's final soil grid exactly."""
    shown: dict[str, object] = {}
    for m in recorded.on("/rex/scene/soil"):
        for gone in m.value.deletions:
            shown.pop(gone.id, None)
        for entity in m.value.entities:
            shown[entity.id] = entity.triangles[0]
    soil = recorded.ground.soil
    solid = (soil.removed_by == 0) & (soil.object_id == 0)
    faces = exposed_faces(solid, solid | (soil.object_id != 0))
    want = {}
    for name, region in soil_chunks(soil.shape):
        mesh = faces_mesh(faces, soil.origin_m, soil.resolution_m, region)
        if not mesh.is_empty:
            want[f"column/{name}"] = mesh
    assert set(shown) == set(want)
    for key, mesh in want.items():
        triangles = shown[key]
        points = np.array([[p.x, p.y, p.z] for p in triangles.points])  # type: ignore[attr-defined]
        assert np.allclose(points, mesh.vertices, atol=1e-6)
        assert list(triangles.indices) == mesh.faces.ravel().tolist()  # type: ignore[attr-defined]
    removed = recorded.on("/rex/plot/removed")[-1].value["removed_m3"]
    logged = sum(e.data.get("removed_m3") or 0.0 for e in recorded.log.events
                 if e.kind == "report")
    assert removed == pytest.approx(logged, abs=1e-9)
    assert removed == pytest.approx(soil.excavated_m3, abs=1e-5)


def test_beliefs_follow_the_world_model_events(recorded: Recorded) -> None:
    """/rex/scene/belief: each object change of the log is a box of its bounds at its time."""
    changes = [e for e in recorded.log.events if e.kind == "world_model"
               and e.data.get("bounds") is not None]
    boxes = [(m.log_time_ns, entity) for m in recorded.on("/rex/scene/belief")
             for entity in m.value.entities if entity.id.startswith("object/")]
    assert len(boxes) == len(changes) > 0
    for (t_ns, entity), e in zip(boxes, changes, strict=True):
        b = e.data["bounds"]
        assert isinstance(b, dict) and t_ns == ns_of(e.t_s)
        cube = entity.cubes[0]
        assert cube.size.x == pytest.approx(b["max_x"] - b["min_x"], abs=1e-9)
        assert cube.pose.position.z == pytest.approx((b["max_z"] + b["min_z"]) / 2, abs=1e-9)


def test_the_plot_series_hold_the_runs_numbers(recorded: Recorded) -> None:
    """Clearance's minimum is the result's min clearance; gas and tool have a sample per change."""
    clearance = [m.value for m in recorded.on("/rex/plot/clearance")]
    assert min(c["clearance_m"] for c in clearance) == pytest.approx(
        recorded.result.stats.min_clearance_m, abs=1e-6)
    assert {m.value["tool"] for m in recorded.on("/rex/plot/tool")} >= {
        "scanner", "primary", "secondary"}
    assert all(m.value["gas_ppm"] == 0.0 for m in recorded.on("/rex/plot/gas"))


def test_the_same_run_writes_the_same_bytes(tmp_path: Path) -> None:
    """Same world and seed, two processes: byte-identical MCAP files, which `rex report` reads."""
    files = []
    for name in ("a.mcap", "b.mcap"):
        done = subprocess.run([sys.executable, "-m", "rex_bt.cli", "run", "--mcap",
                               str(tmp_path / name)], capture_output=True, text=True, cwd=REPO,
                              check=False, timeout=120)
        assert done.returncode == 0, done.stderr
        files.append((tmp_path / name).read_bytes())
    assert files[0] == files[1]


def test_rex_report_reads_the_mcap_as_it_reads_the_log(recorded: Recorded,
                                                       capsys: pytest.CaptureFixture[str]) -> None:
    """`rex report run.mcap` prints what `rex report run.jsonl` prints, and exits alike."""
    shown = []
    for path in (recorded.log_path, recorded.mcap_path):
        status = main(["report", str(path)])
        shown.append((status, capsys.readouterr()))
    assert shown[0][0] == shown[1][0] == 0
    assert shown[0][1].out == shown[1][1].out and "REX run" in shown[0][1].out
    assert shown[1][1].err == ""


def test_a_cut_off_mcap_reads_the_ticks_it_holds(recorded: Recorded, tmp_path: Path) -> None:
    """An MCAP cut off mid-run (a killed run: no footer) gives its first ticks, truncated."""
    raw = recorded.mcap_path.read_bytes()
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(raw[: len(raw) * 2 // 3])
    log = read_run_log(cut)
    assert log.truncated and log.result is None
    assert 0 < len(log.ticks) < len(recorded.log.ticks)
    assert log.ticks == recorded.log.ticks[: len(log.ticks)]


def test_an_mcap_that_is_not_a_run_is_one_line(tmp_path: Path,
                                               capsys: pytest.CaptureFixture[str]) -> None:
    """An MCAP without the run's record: `rex report` says so in one line, exit 2."""
    other = tmp_path / "other.mcap"
    other.write_bytes(MCAP_MAGIC + b"\x00" * 40)
    assert main(["report", str(other)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "/rex/record" in err


def test_a_resumed_run_records_the_saved_motions_too(tmp_path: Path) -> None:
    """`--resume S --mcap F`: the arm's frames cover the saved run's motions and the new ones."""
    state, mcap = tmp_path / "S.state", tmp_path / "resumed.mcap"
    assert main(["run", "--fault", "stop@300s", "--state", str(state), "--json"]) == 1
    assert main(["run", "--resume", str(state), "--mcap", str(mcap), "--json"]) == 0
    log = read_run_log(mcap)
    motions = [e.payload for e in log.events if isinstance(e.payload, MotionEvent)]
    saved = [e for e in log.events if e.kind == "resume"]
    assert saved and motions[0].t0_s < saved[0].t_s  # some motions came from the saved run
    samples = sum(len(m.motion.times_s) for m in motions)
    halts = sum(isinstance(e.payload, HaltEvent) and e.payload.arm_q is not None
                for e in log.events)
    frames = [m for m in decode_mcap(mcap) if m.topic == "/tf"]
    # the stowed arm at 0, each sample, each halted command's arm, where the saved run left it
    assert len(frames) == 1 + samples + halts + 1


def test_the_arms_shapes_hang_on_its_frames_and_only_the_mounted_tool_shows(
        recorded: Recorded) -> None:
    """Each link shape is locked to a /tf frame; one tool shows at a time, the others deleted."""
    tf = recorded.on("/tf")[0].value.transforms
    frames = {"site", *(t.child_frame_id for t in tf)}
    shown: set[str] = set()
    for m in recorded.on("/rex/scene/robot"):
        for gone in m.value.deletions:
            shown.discard(gone.id)
        for entity in m.value.entities:
            assert entity.frame_id in frames and entity.frame_locked
            shown.add(entity.id)
        tools = {tool for tool in ("scanner", "primary", "secondary")
                 if f"link/{tool}_0" in shown}
        assert len(tools) <= 1, tools
    assert "link/boom_0" in shown and "link/secondary_0" in shown  # the run ends on the air knife
