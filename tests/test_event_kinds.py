"""Every event kind is a frozen dataclass whose JSON reads back as the same payload."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import pytest

from rex_bt.interface import TimedMotion, WorkCommand, WorkPass
from rex_bt.record import event_kinds as ek
from rex_bt.record.event_json import EventDataError
from rex_bt.record.events import Event
from rex_bt.world.geometry import Cuboid

BOX = ek.box(Cuboid((0.1, 0.2, -0.5), (0.4, 0.5, -0.1234567891)))
SAMPLES: list[ek.Payload] = [
    ek.StepEvent(3, "primary", "origin corner", "dig", "primary::corner", BOX, "+x"),
    ek.StepEvent(1, "start", "site", "start", "start", None, None),
    ek.TreeEvent("Scan plan", "[-] REX"),
    ek.TreeShapeEvent(({"i": 0, "p": -1, "name": "REX", "cls": "Sequence", "kind": "Sequence"},)),
    ek.TreeStatusEvent("RSI", ("running", "", "")),
    ek.TickEvent("RUNNING", "Operate scan", 0, 4, 1),
    ek.BlackboardEvent("/rex/run_0/path", "scan", "Preplan"),
    ek.BlackboardEvent("/rex/run_0/failure", "unreachable", "Plan", "primary::corner"),
    ek.TransitionEvent("primary", "scan::target_found", "found it"),
    ek.WorldModelEvent("object_added", "pipe", role="target", status="mapped", bounds=BOX,
                       uncertainty_m=0.05),
    ek.WorldModelEvent("domain_active", "top slice", domain=BOX),
    ek.WorldModelEvent("map_disagreed", "pipe", map_bounds=BOX, scan_bounds=BOX,
                       map_uncertainty_m=0.1, scan_uncertainty_m=0.02,
                       scan_minus_map_m=(0.1, 0.0, 0.0), source="radar"),
    ek.CommandEvent("primary", "+x", BOX, 3, 12.5),
    ek.CommandEvent("primary", "+x", BOX, 2, 8.0, True),
    ek.ReportEvent("scan", ("sonar",), detections=2),
    ek.ReportEvent("work", (), removed_m3=0.01, contacts=1, strikes=0, halted=False),
    ek.StrikeEvent("primary command 1", BOX, "nothing known", "tie_bar"),
    ek.MotionEvent(TimedMotion("primary", 1.5, (0.0, 1.5), ((0.0, 1.0), (0.5, 1.0))), 10.0, BOX),
    ek.MotionEvent(TimedMotion("scanner", 2.0, (0.0, 2.0), ((0.0,), (1.0,))), 0.0),
    ek.ToolChangeEvent(None, "scanner", 90.0),
    ek.TruckMoveEvent((-0.9, 0.762, 0.0), (0.5, -1.2, 1.570796), 612.5, "the far end"),
    ek.GuardEvent("Gas alarm", "halted", "gas 40 ppm"),
    ek.HaltEvent("operator stop"),
    ek.HaltEvent("Operate primary halted", (0.1, 0.2)),
    ek.SafeStateEvent(tool_off=True, stowed=False),
    ek.ResumeEvent("the operator pressed Resume"),
    ek.ResumeEvent("resumed from a saved state", 42),
    ek.OutcomeEvent("exposed", "done"),
    ek.ExceptionEvent("ValueError", "bad", "Traceback ..."),
    ek.ListenerFailedEvent("Viewer", "ValueError", "bad"),
]


def test_every_kind_has_a_sample() -> None:
    """The samples below cover every registered kind (a new kind needs one)."""
    assert {type(p) for p in SAMPLES} == set(ek.KINDS.values())


@pytest.mark.parametrize("payload", SAMPLES, ids=lambda p: p.KIND)
def test_json_round_trip(payload: ek.Payload) -> None:
    """to_json survives a JSON dump and from_json gives back an equal, frozen payload."""
    data = json.loads(json.dumps(payload.to_json()))
    back = ek.KINDS[payload.KIND].from_json(data)
    assert back == payload
    assert Event.of(1.0, 2, payload.KIND, data) == Event(1.0, 2, payload)
    field = dataclasses.fields(back)[0].name
    with pytest.raises(dataclasses.FrozenInstanceError):
        setattr(back, field, None)


def test_optional_fields_are_left_out_when_unset() -> None:
    """A first send has no `resent` key; a command's halt has `q`, the run's halt has none."""
    assert "resent" not in SAMPLES[12].to_json() and SAMPLES[13].to_json()["resent"] is True
    assert ek.HaltEvent("x").to_json() == {"reason": "x"}
    assert ek.StepEvent(1, "start", "", "", "", None, None).to_json()["domain"] is None


@pytest.mark.parametrize(("kind", "data", "says"), [
    ("soil", {"tool": "primary", "removed_m3": 0.1}, "unknown event kind 'soil'"),
    ("step", {"n": 1}, "missing field 'activity'"),
    ("guard", {"guard": "g", "state": "ok", "detail": "", "extra": 1}, "unknown field 'extra'"),
    ("tick", {"status": "R", "tip": "", "clips": "1", "passed": 0, "extensions": 0},
     "tick.clips: expected int"),
    ("report", {"kind": "dig", "faults": []}, "report.kind: expected one of"),
    ("command", {"tool": "primary", "heading": "+x", "volume": {"min_x": 0}, "passes": 1,
                 "duration_s": 1.0}, "a box without"),
])
def test_data_that_does_not_fit_is_refused(kind: str, data: dict[str, object], says: str) -> None:
    """An unknown kind, a missing or unknown field, a wrong type: one EventDataError naming it."""
    with pytest.raises(EventDataError, match=says):
        ek.payload_of(kind, data)


def test_command_event_is_built_from_the_command() -> None:
    """`CommandEvent.of` takes heading and volume from the command, rounds the duration."""
    command = WorkCommand("primary", "-y", BOX, (WorkPass(BOX, 1.0),))
    event = ek.CommandEvent.of("primary", command, 1, 1.23456, resent=True)
    assert (event.heading, event.volume, event.duration_s, event.resent) == ("-y", BOX, 1.235,
                                                                             True)


def test_the_architecture_table_lists_exactly_the_kinds() -> None:
    """docs/ARCHITECTURE.md's event table has one row per registered kind, and no `soil`."""
    doc = (Path(__file__).resolve().parents[1] / "docs" / "ARCHITECTURE.md").read_text()
    table = doc[doc.index("| kind | fields |"):]
    table = table[:table.index("\n\n")]
    rows = [line.split("|")[1].strip().strip("`") for line in table.splitlines()
            if line.startswith("| `")]
    assert sorted(rows) == sorted(ek.KINDS) and "soil" not in rows


def _field_types() -> dict[str, set[str]]:
    """Each data field's type by name, over every kind (None, for a field left out, dropped)."""
    import typing

    types: dict[str, set[str]] = {}
    for kind, cls in ek.KINDS.items():
        wire = ek._MotionJSON if kind == "motion" else cls  # the motion's flat JSON form
        hints = typing.get_type_hints(wire, vars(ek))
        for f in dataclasses.fields(wire):
            args = [a for a in typing.get_args(hints[f.name]) if a is not type(None)]
            shown = str(args[0] if len(args) == 1 and hints[f.name].__class__.__name__ in (
                "UnionType", "_UnionGenericAlias") else hints[f.name])
            types.setdefault(f.name, set()).add(shown)
    return types


def test_each_field_name_has_one_type_in_every_kind() -> None:
    """A field name means one type wherever it appears (region, feedback, q), so logs tabulate."""
    mixed = {name: kinds for name, kinds in _field_types().items() if len(kinds) > 1}
    assert mixed == {}


def test_feedback_is_one_message_per_node() -> None:
    """A tree snapshot's feedback is a list aligned with the status letters, "" for none."""
    event = ek.TreeStatusEvent.of("RSI", {"1": "gas 0 ppm"})
    assert event.to_json() == {"status": "RSI", "feedback": ["", "gas 0 ppm", ""]}
    assert event.feedback_by_index == {"1": "gas 0 ppm"}
