"""A fault inside a leaf halts the run with the reason; nothing is lost."""

from __future__ import annotations

from pathlib import Path

import pytest

from rex_bt.machine import Machine
from rex_bt.runner import run_world

WORLDS = Path(__file__).resolve().parent.parent / "worlds"


def test_a_leaf_that_raises_halts_the_run_and_keeps_the_log(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """The machine failing mid-run ends `halted` with the fault named, the events kept."""
    calls = {"n": 0}
    real = Machine.prepare

    def failing(self, *args, **kwargs):  # type: ignore[no-untyped-def]
        calls["n"] += 1
        if calls["n"] == 3:
            raise RuntimeError("hydraulic pressure lost")
        return real(self, *args, **kwargs)

    monkeypatch.setattr(Machine, "prepare", failing)
    events = []
    result = run_world(WORLDS / "paper_example.yaml", listeners=[events.append])
    assert result.outcome == "halted"
    assert result.reason == "fault in Operate scan: RuntimeError: hydraulic pressure lost"
    assert [e.kind for e in events][-1] == "outcome"
    assert any(e.kind == "world_model" and e.data["change"] == "object_added"
               and e.data["name"] == "found_1" for e in events)
