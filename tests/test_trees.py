"""The tree is the paper's state-transition diagram; its fallbacks try alternatives, then why."""

from __future__ import annotations

import py_trees
from tree_fixtures import WORLDS, tick_statuses, tick_world

from rex_bt.run.trees import create_rex_tree

FAR_TRUCK = "truck: {x: -3.7 m, y: 2.5, yaw: 0 deg}"  # the top slice: beyond the plumb auger


def test_the_tree_renders_offline_without_setup() -> None:
    """`rex tree` needs no world: every activity's plan, operate and evaluate leaf is there."""
    text = py_trees.display.ascii_tree(create_rex_tree())
    for name in ("Safety guards", "Monitor/Controller", "Start", "Preplan", "Stop"):
        assert name in text
    for activity in ("scan", "primary", "secondary"):
        for leaf in ("Plan", "Operate", "Evaluate"):
            assert f"{leaf} {activity}" in text


def test_the_tree_shows_each_activitys_alternatives_before_unreachable() -> None:
    """`rex tree` lists every alternative as a selector branch, in order, `unreachable` last."""
    text = py_trees.display.ascii_tree(create_rex_tree())
    for activity, branches in {
        "Secondary": ["with another heading, up to 3 times", "with the plunged lance",
                      "as a trench", "unreachable"],
        "Primary": ["leaning, up to 2 times", "with another heading, up to 2 times",
                    "with the air knife", "unreachable"],
        "Scan": ["from closer", "unreachable"],
    }.items():
        block = text.split(f"{activity} alternatives", 1)[1]
        at = [block.index(f"{activity} {b}") for b in branches]
        assert at == sorted(at), activity
        assert f"Retry {activity.lower()} {branches[0].split(',')[0]}" in block
    assert "Primary not failed?" in text and "Primary fallbacks" in text
    assert "Operate secondary\n                        --> Evaluate primary" in text


def test_an_unreachable_site_ends_through_the_scan_fallback() -> None:
    """A truck parked 9 m away: the scan, then closer, then unreachable with where to park."""
    text = (WORLDS / "paper_example.yaml").read_text().replace(
        "truck: {x: -0.9 m, y: 2.5, yaw: 0 deg}", "truck: {x: -9 m, y: 2.5, yaw: 0 deg}")
    run = tick_world(text)
    assert run.tips == [
        (0, "Start"), (1, "Preplan"), (2, "Operate scan"), (20, "Scan unreachable"), (21, "Stop"),
    ]
    assert run.ctx.outcome == "unreachable"
    assert "out_of_reach" in run.ctx.reason
    assert [(s.activity, s.rule) for s in run.ctx.steps] == [
        ("start", "start::init"), ("preplan", "preplan::map"), ("scan", "scan_plan::site"),
        ("scan", "fallback::scan_closer"), ("stop", "stop::unreachable")]
    assert "alternatives tried: scan_closer: scanner cannot work the top surface, closer" in (
        run.ctx.reason)
    assert run.ctx.reason.endswith(
        "the target lies 5.5 m beyond the scanner's reach; park the truck within 5.0 m of "
        "(1.5, 1.0) along -x")


def test_a_primary_that_cannot_work_plumb_leans_tick_by_tick() -> None:
    """Out of the plumb auger's reach, the top slice fails, then its leaning branch runs it."""
    text = (WORLDS / "paper_example.yaml").read_text().replace(
        "truck: {x: -0.9 m, y: 2.5, yaw: 0 deg}", FAR_TRUCK)
    watch = ("Primary activity", "Primary fallbacks", "Primary leaning", "Primary unreachable")
    run = tick_statuses(text, watch, until_steps=6)
    assert run.changes == [
        (0, ("FAILURE", "FAILURE", "INVALID", "INVALID")),
        (30, ("RUNNING", "INVALID", "INVALID", "INVALID")),  # the plumb top slice under way
        (49, ("FAILURE", "RUNNING", "RUNNING", "INVALID")),  # it failed: the lean runs
        (163, ("FAILURE", "SUCCESS", "SUCCESS", "INVALID")),  # the lean's evaluation
        (164, ("FAILURE", "FAILURE", "INVALID", "INVALID")),  # recovered: the next scan
    ]
    steps = [(s.activity, s.region, s.rule) for s in run.ctx.steps]
    assert steps[3:] == [("primary", "top slice", "prim_ex_plan::top_slice"),
                         ("primary", "top slice", "fallback::primary_lean"),
                         ("scan", "top slice floor", "scan_plan::site")]
    assert "lean it 15 deg away from the truck" in run.ctx.steps[4].reason
    assert run.ctx.failure is None and run.ctx.model.has_completed("top slice")


def test_no_tick_advances_the_clock_more_than_five_seconds() -> None:
    """A stop can be honoured promptly: the simulated clock moves at most 5 s per tick."""
    text = (WORLDS / "paper_example.yaml").read_text().replace(
        "truck: {x: -0.9 m, y: 2.5, yaw: 0 deg}", "truck: {x: -9 m, y: 2.5, yaw: 0 deg}")
    run = tick_world(text)
    steps = [b - a for a, b in zip([0.0, *run.clock_s], run.clock_s, strict=False)]
    assert max(steps) <= 5.0 + 1e-9


def test_a_target_too_deep_ends_not_found_tick_by_tick() -> None:
    """Scan, scan again, top slice, scan, the closer scan, stop: rule 2, then its fallback."""
    run = tick_world((WORLDS / "too_deep.yaml").read_text())
    assert run.tips == [
        (0, "Start"), (1, "Preplan"),
        (2, "Operate scan"), (29, "Evaluate scan"),
        (30, "Operate scan"), (39, "Evaluate scan"),
        (40, "Operate primary"), (242, "Evaluate primary"),
        (243, "Operate scan"), (270, "Evaluate scan"),
        (271, "Operate scan"), (278, "Evaluate scan"),  # the closer scan (fallback::scan_closer)
        (279, "Scan unreachable"), (280, "Stop"),
    ]
    assert run.ctx.outcome == "not_found"
    assert run.ctx.reason == (
        "target not found after 3 scans and the top slice; alternatives tried: "
        "scan_closer: target not found after 4 scans and the top slice")
    assert run.ctx.machine.q.tolist() == run.ctx.machine.arm.q_stow.tolist()


def test_rex_tree_prints_the_fallback_branches() -> None:
    """`rex tree` on the command line shows each activity's alternatives under its fallbacks."""
    import subprocess
    import sys

    done = subprocess.run([sys.executable, "-m", "rex_bt.cli", "tree"], capture_output=True,
                          text=True, check=False, timeout=120)
    assert done.returncode == 0, done.stderr
    for name in ("Primary fallbacks", "Primary leaning", "Primary with another heading",
                 "Primary with the air knife", "Secondary with the plunged lance",
                 "Secondary as a trench", "Scan from closer", "Scan unreachable"):
        assert name in done.stdout
