"""Tests for robot.clearance: coal distances against analytic values, soil and free space."""

from __future__ import annotations

import itertools
from typing import Any

import coal
import numpy as np
import pytest
from robot_fixtures import SITE, arm

from robot.clearance import (
    SHANK_SOIL_SLACK_M,
    SOIL_SLACK_M,
    Box,
    ClearanceChecker,
    soil_boxes,
    subtract,
)
from robot.ik import ToolIk
from robot.model import TOOL_LINKS, RexArm

__all__ = ["arm"]
DOWN = np.array([0.0, 0.0, -1.0])


def _auger_down(arm: RexArm) -> tuple[np.ndarray, np.ndarray]:
    """Return a configuration with the tool exactly vertical (wrist pitch cancels the arm)."""
    boom, fold = 0.8, 1.6
    q = np.array([0.0, boom, fold, 0.3, boom - fold + np.pi / 2, 0.0, 0.0])
    np.testing.assert_allclose(arm.tool_axis(q, "primary"), DOWN, atol=1e-12)
    return q, arm.tool_position(q, "primary")


def test_distance_to_box_matches_the_analytic_box_to_box_distance(arm: RexArm) -> None:
    """With the auger straight down, its cutter-to-box distance equals the analytic gap."""
    q, (x, y, z) = _auger_down(arm)
    # Cutter: cylinder r = 0.15 from the tip z up 0.3 m; one box 0.4 m below, one 0.15 m beside.
    below = Box((x - 0.2, y - 0.2, z - 0.8), (x + 0.2, y + 0.2, z - 0.4), "below")
    beside = Box((x + 0.3, y - 0.1, z), (x + 0.5, y + 0.1, z + 0.2), "beside")
    ck = ClearanceChecker(arm, "primary", [below, beside], [Box((0, 0, -2), (2, 2, 0))], SITE)
    dist = ck.distances(q)
    assert dist[("primary_cutter", "below")] == pytest.approx(0.4, abs=1e-6)
    assert dist[("primary_cutter", "beside")] == pytest.approx(0.15, abs=1e-6)
    report = ck.check(q)
    assert report.ok and report.closest_pair == ("primary_cutter", "beside")
    assert report.min_clearance_m == pytest.approx(0.15, abs=1e-6)


def test_tolerance_violation_names_the_pair(arm: RexArm) -> None:
    """A box closer than its tolerance is an obstacle violation naming the geometry and the box."""
    q, (x, y, z) = _auger_down(arm)
    pipe = Box((x - 0.2, y - 0.2, z - 0.3), (x + 0.2, y + 0.2, z - 0.1), "pipe", tolerance_m=0.15)
    report = ClearanceChecker(arm, "primary", [pipe], [], SITE).check(q)
    assert report.violation is not None and report.violation.kind == "obstacle"
    assert report.violation.pair == ("primary_cutter", "pipe")
    assert report.violation.distance_m == pytest.approx(0.1, abs=1e-6)


def test_only_the_cutting_zone_may_enter_soil(arm: RexArm) -> None:
    """The cutter may be in soil; the shank in soil is a soil violation unless the soil is free."""
    ik = ToolIk(arm)
    q_cut = ik.solve("primary", np.array([0.7, 0.7, -0.28]), DOWN, arm.q_stow).q
    assert ClearanceChecker(arm, "primary", [], [], SITE).check(q_cut).ok
    q_deep = ik.solve("primary", np.array([0.7, 0.7, -0.6]), DOWN, q_cut).q
    report = ClearanceChecker(arm, "primary", [], [], SITE).check(q_deep)
    assert report.violation is not None and report.violation.pair == ("primary", "soil")
    hole = Box((0.5, 0.5, -0.35), (0.9, 0.9, 0.0), "hole")
    assert ClearanceChecker(arm, "primary", [], [hole], SITE).check(q_deep).ok


def test_soil_is_the_slab_minus_free_space() -> None:
    """Soil boxes plus free boxes tile the slab: volumes add up and none overlaps a free box."""
    free = (Box((0.2, 0.2, -0.6), (0.6, 0.6, 0.0)), Box((0.4, 0.4, -1.0), (1.0, 0.9, -0.3)))
    soil = soil_boxes(SITE, free)
    slab = soil_boxes(SITE, ())
    free_union = free[0].volume_m3 + sum(b.volume_m3 for b in subtract(free[1], free[0]))
    assert sum(b.volume_m3 for b in soil) == pytest.approx(slab[0].volume_m3 - free_union)
    for s in soil:
        for f in free:
            overlap = np.minimum(s.hi, f.hi) - np.maximum(s.lo, f.lo)
            assert np.any(overlap <= 1e-12)


def test_tool_against_the_truck_is_a_self_violation(arm: RexArm) -> None:
    """Folding the auger into the truck bed is reported as a self-collision with the truck."""
    q = arm.q_stow.copy()
    q[0] = 3.0  # slew round over the bed, tool hanging into it
    q[3] = 0.8
    report = ClearanceChecker(arm, "primary", [], [], SITE).check(q)
    assert report.violation is not None and report.violation.kind == "self"
    assert report.violation.pair[1] in ("base_link", "tool_rack")


def test_a_path_check_agrees_with_checking_each_sample(arm: RexArm) -> None:
    """check_path (culled for all samples at once) reports what per-sample checks report.

    The first violation is the first sample that breaks a rule, with the same pair and
    distance; without one, the closest approach is the minimum over the samples.
    """
    rng = np.random.default_rng(9)
    obstacles = [Box((0.0, 0.9, -1.3), (SITE.hi[0], 1.0, -1.2), "pipe", 0.0),
                 Box((0.7, 0.0, -0.86), (0.8, SITE.hi[1], -0.76), "cable", 0.15)]
    free = [Box((0.2, 0.2, -0.6), (0.6, 0.6, 0.0), "hole")]
    checker = ClearanceChecker(arm, "primary", obstacles, free, SITE)
    ik = ToolIk(arm)
    q_hole = ik.solve("primary", np.array([0.4, 0.4, -0.3]), DOWN, arm.q_stow).q
    violations = 0
    for _ in range(12):
        q_b = np.clip(q_hole + rng.normal(0.0, 0.3, 7), arm.q_lower, arm.q_upper)
        qs = q_hole + np.linspace(0.0, 1.0, 30)[:, None] * (q_b - q_hole)
        path = checker.check_path(qs)
        singles = [checker.check(q) for q in qs]
        bad = [k for k, r in enumerate(singles) if not r.ok]
        if bad:
            violations += 1
            assert path.violation is not None and path.violation.sample == bad[0]
            v = singles[bad[0]].violation
            assert v is not None
            assert (path.violation.kind, path.violation.pair) == (v.kind, v.pair)
            assert path.violation.distance_m == v.distance_m
        else:
            assert path.ok
            assert path.min_clearance_m == min(r.min_clearance_m for r in singles)
    assert 0 < violations < 12  # both branches were exercised


def test_legs_checked_together_answer_as_each_checked_alone(arm: RexArm) -> None:
    """check_path over several legs with marks: each leg's answer is the one it gets alone.

    The first violation is the first leg's that breaks a rule alone (same sample, pair and
    distance); the closest approach at each mark is what folding the legs' own reports in
    order gives (the first strictly closer one wins), pair included.
    """
    rng = np.random.default_rng(4)
    obstacles = [Box((0.0, 0.9, -1.3), (SITE.hi[0], 1.0, -1.2), "pipe", 0.0),
                 Box((0.7, 0.0, -0.86), (0.8, SITE.hi[1], -0.76), "cable", 0.15),
                 Box((0.1, 0.1, -0.7), (0.3, 0.3, -0.65), "duct", 0.05)]
    free = [Box((0.2, 0.2, -0.6), (0.6, 0.6, 0.0), "hole")]
    checker = ClearanceChecker(arm, "primary", obstacles, free, SITE)
    q_hole = ToolIk(arm).solve("primary", np.array([0.4, 0.4, -0.3]), DOWN, arm.q_stow).q
    broken = 0
    for _ in range(16):
        ends = [q_hole] + [np.clip(q_hole + rng.normal(0.0, 0.25, 7), arm.q_lower, arm.q_upper)
                           for _ in range(int(rng.integers(2, 5)))]
        legs = [a + np.linspace(0.0, 1.0, int(rng.integers(3, 25)))[1:, None] * (b - a)
                for a, b in itertools.pairwise(ends)]
        marks = np.cumsum([len(leg) for leg in legs]).tolist()
        together = checker.check_path(np.concatenate(legs), marks=marks)
        alone = [checker.check_path(leg) for leg in legs]
        first_bad = next((t for t, r in enumerate(alone) if not r.ok), None)
        folded = (np.inf, ("", ""))
        for t, rep in enumerate(alone[:first_bad]):
            if rep.min_clearance_m < folded[0]:
                folded = (rep.min_clearance_m, rep.closest_pair)
            assert together.at_marks[t] == folded
        if first_bad is None:
            assert together.ok
            assert (together.min_clearance_m, together.closest_pair) == folded
        else:
            broken += 1
            v, w = together.violation, alone[first_bad].violation
            assert v is not None and w is not None
            start = marks[first_bad - 1] if first_bad else 0
            assert (v.sample - start, v.kind, v.pair, v.distance_m) == (
                w.sample, w.kind, w.pair, w.distance_m)
    assert 0 < broken < 16  # both branches were exercised


def test_soil_boxes_are_the_same_whether_or_not_a_prefix_was_cached() -> None:
    """The per-prefix cache gives the pieces a from-scratch subtraction gives."""
    free = tuple(Box((0.1 * k, 0.1, -0.2 - 0.1 * k), (0.1 * k + 0.4, 0.7, 0.0), f"f{k}")
                 for k in range(6))
    warm = [soil_boxes(SITE, free[:m]) for m in range(len(free) + 1)]
    pieces = [soil_boxes(SITE, ())[0]]  # from the slab, subtracting every box afresh
    for f in free:
        pieces = [p for piece in pieces for p in subtract(piece, f)]
    assert warm[-1] == tuple(p for p in pieces if p.volume_m3 > 1e-12)


Row = dict[str, Any]  # one sample's exact distances by rule


def _unculled(checker: ClearanceChecker, qs: np.ndarray, shank: tuple[str, ...]) -> list[Row]:
    """Every pair's exact distance at every sample, no bound consulted, in the rules' order."""
    arm, links, out = checker.arm, checker.links, []
    soil_geoms = [int(i) for i in checker.moving if checker.in_soil_rule[i]]
    slack = {i: max(SOIL_SLACK_M, SHANK_SOIL_SLACK_M) if links[i] in shank else SOIL_SLACK_M
             for i in soil_geoms}

    def pose(i: int) -> coal.Transform3s:
        p = arm.collision_data.oMg[checker.gids[i]]
        return coal.Transform3s(p.rotation, p.translation)

    def dist(i: int, shape: coal.CollisionGeometry, at: coal.Transform3s) -> float:
        return float(coal.distance(checker.shapes[i], pose(i), shape, at,
                                   coal.DistanceRequest(), coal.DistanceResult()))

    obstacles = list(enumerate(checker.obstacles.boxes))
    for q in qs:
        arm.update_geometry(q)
        out.append({
            "obstacle": {(links[i], b.name): (dist(i, *checker.obstacles.coal(j)), b.tolerance_m)
                         for i in map(int, checker.moving) for j, b in obstacles},
            "soil": [(links[i], dist(i, *checker.soil.coal(j)), -slack[i])
                     for i in soil_geoms for j in range(len(checker.soil.boxes))],
            "self": [((links[i], links[j]), dist(i, checker.shapes[j], pose(j)))
                     for i, j in checker.self_pairs],
        })
    return out


def _expected(rows: list[Row], stop: bool) -> tuple[float, tuple[str, str], Any]:
    """Closest approach, its pair and the first broken rule (sample, kind, what broke it)."""
    best, best_pair, first = np.inf, ("", ""), None
    for k, row in enumerate(rows):
        for pair, (d, _) in row["obstacle"].items():
            if d < best:
                best, best_pair = d, pair
        broken = {p: d for p, (d, tol) in row["obstacle"].items() if d < tol}
        soil = [(link, d, req) for link, d, req in row["soil"] if d < req]
        own = [(pair, d) for pair, d in row["self"] if d < 0.0]
        if first is None and (broken or soil or own):
            first = ((k, "obstacle", broken) if broken
                     else (k, "soil", soil[0]) if soil else (k, "self", own[0]))
            if stop:
                break
    return best, best_pair, first


@pytest.mark.parametrize("tool", ["primary", "scanner"])
def test_culling_skips_only_pairs_that_cannot_change_the_answer(arm: RexArm, tool: str) -> None:
    """check_path's answers are those of measuring every pair at every sample exactly.

    Paths through the hole, the soil around it, three buried boxes and the truck: the first
    breaking sample and rule, the soil and self pair in the rules' order (the obstacle pair is
    one that breaks its tolerance there), and the closest approach up to it, pair included.
    """
    rng = np.random.default_rng(15)
    obstacles = [Box((0.0, 0.9, -1.3), (SITE.hi[0], 1.0, -1.2), "pipe", 0.0),
                 Box((0.7, 0.0, -0.86), (0.8, SITE.hi[1], -0.76), "cable", 0.15),
                 Box((0.1, 0.1, -0.7), (0.3, 0.3, -0.65), "duct", 0.05)]
    free = [Box((0.2, 0.2, -0.6), (0.6, 0.6, 0.0), "hole")]
    checker = ClearanceChecker(arm, tool, obstacles, free, SITE)
    q_hole = ToolIk(arm).solve(tool, np.array([0.4, 0.4, -0.3]), DOWN, arm.q_stow).q
    kinds: set[str] = set()
    for trial in range(40):
        spread = 0.3 if trial % 4 else 1.5  # now and then far: into the soil and the truck
        q_a, q_b = (np.clip(q_hole + rng.normal(0.0, spread, 7), arm.q_lower, arm.q_upper)
                    for _ in range(2))
        qs = q_a + np.linspace(0.0, 1.0, int(rng.integers(1, 40)))[:, None] * (q_b - q_a)
        rows = _unculled(checker, qs, TOOL_LINKS[tool][0])
        for stop in (True, False):
            report = checker.check_path(qs, stop_at_first=stop)
            best, best_pair, first = _expected(rows, stop)
            assert (report.min_clearance_m, report.closest_pair) == (best, best_pair)
            v = report.violation
            if first is None:
                assert v is None
                continue
            assert v is not None and (v.sample, v.kind) == first[:2]
            kinds.add(v.kind)
            if v.kind == "obstacle":
                assert first[2][v.pair] == v.distance_m
            elif v.kind == "soil":
                assert (v.pair[0], v.distance_m, v.required_m) == first[2]
            else:
                assert (v.pair, v.distance_m) == first[2]
    assert kinds == {"obstacle", "soil", "self"}  # every rule's branch was exercised
