"""The machine's failed plans say where the links met soil, searched only when someone asks."""

from __future__ import annotations

from pathlib import Path

import pytest

import rex_bt.machine as machine_module
from rex_bt.behaviours.activities.base import element_of
from rex_bt.machine import Machine, Unworkable
from rex_bt.world.geometry import Cuboid
from rex_bt.world.scenario import load_scenario

DEEP = Path(__file__).resolve().parents[1] / "worlds" / "deep_flange.yaml"
HOLE = Cuboid((0.70, 0.70, -1.8), (0.76, 0.76, 0.0))  # 6 cm wide, 1.8 m deep: the lance rubs
BOTTOM = Cuboid((0.70, 0.70, -1.8), (0.76, 0.76, -1.7))


def test_the_graze_search_runs_only_when_a_failures_grazes_are_asked_for(
        monkeypatch: pytest.MonkeyPatch) -> None:
    """A soil failure costs no graze search until `grazes` is read, and then one."""
    calls: list[int] = []
    search = machine_module.swept_grazes

    def counted(*args: object, **kwargs: object) -> object:
        calls.append(1)
        return search(*args, **kwargs)  # type: ignore[arg-type]

    monkeypatch.setattr(machine_module, "swept_grazes", counted)
    spec = load_scenario(DEEP).spec
    machine = Machine(spec, find_grazes=True)
    machine.mount("secondary")
    failed = machine.prepare("secondary", BOTTOM, "down", element_of(spec.tools, "secondary"),
                             [], [HOLE])
    assert isinstance(failed, Unworkable) and "soil" in failed.message
    assert calls == []
    assert failed.grazes and {g.side for g in failed.grazes} <= {"-x", "+x", "-y", "+y"}
    assert failed.grazes == failed.grazes and len(calls) == 1
