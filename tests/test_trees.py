"""The tree is the paper's state-transition diagram; its fallbacks end the run with a reason."""

from __future__ import annotations

import py_trees
from tree_fixtures import WORLDS, tick_world

from rex_bt.trees import create_rex_tree


def test_the_tree_renders_offline_without_setup() -> None:
    """`rex tree` needs no world: every activity's plan, operate and evaluate leaf is there."""
    text = py_trees.display.ascii_tree(create_rex_tree())
    for name in ("Safety guards", "Monitor/Controller", "Start", "Preplan", "Stop"):
        assert name in text
    for activity in ("scan", "primary", "secondary"):
        for leaf in ("Plan", "Operate", "Evaluate"):
            assert f"{leaf} {activity}" in text


def test_an_unreachable_site_ends_through_the_scan_fallback() -> None:
    """A truck parked 9 m away: start, preplan, the tool change, then unreachable and stop."""
    text = (WORLDS / "paper_example.yaml").read_text().replace(
        "truck: {x: -0.9 m, y: 2.5, yaw: 0 deg}", "truck: {x: -9 m, y: 2.5, yaw: 0 deg}")
    run = tick_world(text)
    assert run.tips == [
        (0, "Start"), (1, "Preplan"), (2, "Operate scan"), (20, "Scan unreachable"), (21, "Stop"),
    ]
    assert run.ctx.outcome == "unreachable"
    assert "out_of_reach" in run.ctx.reason
    assert [s.activity for s in run.ctx.steps] == ["start", "preplan", "scan", "stop"]


def test_no_tick_advances_the_clock_more_than_five_seconds() -> None:
    """A stop can be honoured promptly: the simulated clock moves at most 5 s per tick."""
    text = (WORLDS / "paper_example.yaml").read_text().replace(
        "truck: {x: -0.9 m, y: 2.5, yaw: 0 deg}", "truck: {x: -9 m, y: 2.5, yaw: 0 deg}")
    run = tick_world(text)
    steps = [b - a for a, b in zip([0.0, *run.clock_s], run.clock_s, strict=False)]
    assert max(steps) <= 5.0 + 1e-9


def test_a_target_too_deep_ends_not_found_tick_by_tick() -> None:
    """Scan, scan again, top slice, scan, stop: the rule-2 fallback, at the ticks expected."""
    run = tick_world((WORLDS / "too_deep.yaml").read_text())
    assert run.tips == [
        (0, "Start"), (1, "Preplan"),
        (2, "Operate scan"), (29, "Evaluate scan"),
        (30, "Operate scan"), (39, "Evaluate scan"),
        (40, "Operate primary"), (242, "Evaluate primary"),
        (243, "Operate scan"), (270, "Evaluate scan"),
        (271, "Stop"),
    ]
    assert run.ctx.outcome == "not_found"
    assert run.ctx.reason == "target not found after 3 scans and the top slice"
    assert run.ctx.machine.q.tolist() == run.ctx.machine.arm.q_stow.tolist()
