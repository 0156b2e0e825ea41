"""The machine digs down as an operator would when the rules ask: long strips, serpentine layers."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from rex_bt.knowledge.rulebook import load_rulebook, shipped_names
from rex_bt.machine import Machine, Prepared, to_box
from rex_bt.run.config import RunConfig
from rex_bt.run.runner import run_world
from rex_bt.world.geometry import Cuboid
from tests.safety_fixtures import paper

REPO = Path(__file__).resolve().parents[1]
LONG_IN_Y = Cuboid((0.3, 0.3, -0.2), (0.6, 1.2, 0.0))  # three times longer along y than x
DOMAIN = Cuboid((0.3, 0.3, -0.2), (0.6, 1.2, 1.0))  # the volume and the air above it


def _passes(serpentine: bool) -> Prepared:
    m = Machine(paper().spec, blend_waypoints=True, serpentine=serpentine)
    m.mount("secondary")
    s = paper().spec.tools.secondary
    prepared = m.prepare("secondary", LONG_IN_Y, "down", (s.reach_x_m, s.reach_y_m, s.reach_z_m),
                         [], [DOMAIN])
    assert isinstance(prepared, Prepared)
    return prepared


def test_a_long_volume_is_worked_in_strips_along_its_length() -> None:
    """Longer in y, passed moving: passes run along y, fewer and quicker, over the same volume."""
    raster, strips = _passes(False), _passes(True)
    assert len(strips.passes) < len(raster.passes)
    assert all(p.swept.size[1] > p.swept.size[0] for p in strips.passes)
    assert sum(p.swept.volume for p in strips.passes) == pytest.approx(LONG_IN_Y.volume)
    assert sum(p.duration_s for p in strips.passes) < sum(p.duration_s for p in raster.passes)


def test_only_keyhole_asks_for_serpentine_layers() -> None:
    """The paper's rulebook keeps its raster and places its tools; keyhole works as an operator."""
    asking = {n for n in shipped_names() if load_rulebook(n).motion.serpentine_layers}
    assert asking == {"keyhole"}
    assert {n for n in shipped_names() if load_rulebook(n).motion.cut_while_moving} == {"keyhole"}


@pytest.mark.slow
def test_the_field_case_is_quicker_dug_as_an_operator_and_as_exposed() -> None:
    """rex_field under keyhole: serpentine strips and cutting while moving save 2 min, as safe."""
    keyhole = load_rulebook("keyhole")
    placed = dataclasses.replace(keyhole, motion=dataclasses.replace(
        keyhole.motion, serpentine_layers=False, cut_while_moving=False))
    world = REPO / "worlds/rex_field.yaml"
    fast, slow = (run_world(world, RunConfig(rules=r)) for r in (keyhole, placed))
    for result in (fast, slow):
        assert result.outcome == "exposed" and result.stats.strikes == 0
        assert result.stats.target_exposed_pct >= 95.0
    assert fast.stats.sim_time_s < slow.stats.sim_time_s - 120.0


def _knife_pass(cut_while_moving: bool, tool: str = "secondary") -> Prepared:
    m = Machine(paper().spec, blend_waypoints=True, serpentine=True,
                cut_while_moving=cut_while_moving)
    m.mount(tool)  # type: ignore[arg-type]
    spec = paper().spec.tools.excavators()[tool]
    prepared = m.prepare(tool, LONG_IN_Y, "down",  # type: ignore[arg-type]
                         (spec.reach_x_m, spec.reach_y_m, spec.reach_z_m), [], [DOMAIN])
    assert isinstance(prepared, Prepared)
    return prepared


def test_a_lance_cutting_while_it_moves_saves_its_traverse_and_no_more() -> None:
    """Each knife pass: its motion plus the cut it does not overlap, never under either part."""
    rate = paper().spec.tools.secondary.rate_m3_s
    placed, moving = _knife_pass(False), _knife_pass(True)
    assert sum(p.duration_s for p in moving.passes) < sum(p.duration_s for p in placed.passes)
    for slow, fast in zip(placed.passes, moving.passes, strict=True):
        assert fast.motion is not None
        cut_s = fast.swept.volume / rate
        assert fast.duration_s == pytest.approx(slow.duration_s, abs=1e-9) or (
            fast.duration_s < slow.duration_s)
        assert fast.duration_s >= max(fast.motion.duration_s, cut_s) - 1e-9


def test_the_auger_bores_in_place_and_gains_nothing() -> None:
    """The auger cuts each element where it stands: its passes last as long either way."""
    placed, moving = _knife_pass(False, "primary"), _knife_pass(True, "primary")
    assert [p.duration_s for p in moving.passes] == [p.duration_s for p in placed.passes]


def test_a_cut_that_outlasts_the_stopping_motion_plans_no_blend(
        monkeypatch: pytest.MonkeyPatch) -> None:
    """Knife passes stepping in and cut-bound are planned stopping only, as long as their cut."""
    import rex_bt.machine as machine_module
    import robot.motion as motion_module

    blends: list[int] = []
    real = motion_module._blend

    def spy(*args: object, **kwargs: object) -> object:
        blends.append(1)
        return real(*args, **kwargs)  # type: ignore[arg-type]

    monkeypatch.setattr(motion_module, "_blend", spy)
    assert machine_module.plan_motion is motion_module.plan_motion
    prepared = _knife_pass(True)
    rate = paper().spec.tools.secondary.rate_m3_s
    later = prepared.passes[1:]
    assert later and len(blends) == 1  # the first pass only: it steps in from elsewhere
    assert all(p.duration_s == pytest.approx(p.swept.volume / rate) for p in later)


def test_a_plan_that_stops_within_the_bound_is_not_blended() -> None:
    """`stop_within_s` at the stopping plan's duration gives that plan; below it, the blend."""
    from robot.motion import MotionPlan, plan_motion

    m = Machine(paper().spec, serpentine=True)  # long strips: several targets a pass
    m.mount("secondary")
    spec = paper().spec.tools.secondary
    element = (spec.reach_x_m, spec.reach_y_m, spec.reach_z_m)
    for plan in m._down_passes("secondary", LONG_IN_Y, element):  # one that a blend speeds
        args = (m.arm, "secondary", m.q, plan.targets, [], [to_box(DOMAIN), plan.swept],
                m.site_box)
        stopping = plan_motion(*args)
        blended = plan_motion(*args, blend=True)
        assert isinstance(stopping, MotionPlan) and isinstance(blended, MotionPlan)
        if blended.vias_blended > 0 and blended.duration_s < stopping.duration_s:
            break
    else:
        raise AssertionError("no pass of the raster is quicker blended")
    within = plan_motion(*args, blend=True, stop_within_s=stopping.duration_s)
    beyond = plan_motion(*args, blend=True, stop_within_s=stopping.duration_s - 1e-3)
    assert isinstance(within, MotionPlan) and isinstance(beyond, MotionPlan)
    assert within.vias_blended == 0 and within.duration_s == stopping.duration_s
    assert beyond.duration_s == blended.duration_s


def test_a_lance_spends_no_cutting_time_in_the_targets_sure_core() -> None:
    """The knife's cut leaves out a solid box it sweeps through; the auger's does not."""
    solid = Cuboid((0.4, 0.3, -0.15), (0.5, 1.2, -0.05))  # a pipe along y through the volume
    for tool in ("secondary", "primary"):
        m = Machine(paper().spec, blend_waypoints=True, serpentine=True, cut_while_moving=True)
        m.mount(tool)  # type: ignore[arg-type]
        spec = paper().spec.tools.excavators()[tool]
        element = (spec.reach_x_m, spec.reach_y_m, spec.reach_z_m)
        plain, cored = (m.prepare(tool, LONG_IN_Y, "down", element, [], [DOMAIN],  # type: ignore[arg-type]
                                  solid=s) for s in ((), (solid,)))
        assert isinstance(plain, Prepared) and isinstance(cored, Prepared)
        if tool == "secondary":
            assert cored.duration_s < plain.duration_s - 0.5 * solid.volume / spec.rate_m3_s
        else:
            assert cored.duration_s == plain.duration_s


@pytest.mark.slow
@pytest.mark.parametrize("world", ["vacuum_keyhole", "parallel_plastic_wet_clay"])
def test_the_sure_cores_lie_inside_the_true_target(world: str,
                                                   monkeypatch: pytest.MonkeyPatch) -> None:
    """Where close views err, every core the knife leaves out lies inside a true object.

    A view 0.5 in off on one world, a cable met by a slit on the other: no soil is cut free.
    """
    import rex_bt.behaviours.activities.work as work
    from rex_bt.world.scenario import load_scenario

    cores: list[Cuboid] = []
    real = work.sure_cores

    def spy(ctx: object) -> list[Cuboid]:
        found = real(ctx)  # type: ignore[arg-type]
        cores.extend(found)
        return found

    monkeypatch.setattr(work, "sure_cores", spy)
    scenario = load_scenario(REPO / "worlds" / f"{world}.yaml")
    result = run_world(REPO / "worlds" / f"{world}.yaml", RunConfig(rules="keyhole"))
    assert result.outcome == "exposed" and cores
    truth = [o.bounds for o in scenario.objects]
    for core in cores:
        inside = core.clipped(scenario.site.bounds)
        assert inside is not None and any(
            all(t.lo[i] <= inside.lo[i] + 1e-9 and inside.hi[i] <= t.hi[i] + 1e-9
                for i in range(3)) for t in truth)


@pytest.mark.slow
@pytest.mark.parametrize("world", ["vacuum_keyhole", "parallel_plastic_wet_clay", "rex_field"])
def test_no_lance_pass_is_shorter_than_its_true_soil_takes(world: str,
                                                          monkeypatch: pytest.MonkeyPatch) -> None:
    """Every knife pass lasts at least its true soil at the knife's rate (cells' overhang aside).

    The ground takes a pass's time from the plan; with cutting while moving and the sure core
    left out, this is what keeps the plan honest: no soil is removed in less time than it takes.
    """
    from rex_bt.sim.site import SimulatedSite
    from rex_bt.world.scenario import load_scenario

    scenario = load_scenario(REPO / "worlds" / f"{world}.yaml")
    rate = scenario.tools.secondary.rate_m3_s
    short: list[tuple[float, float]] = []
    real = SimulatedSite._complete_pass

    def spy(site: SimulatedSite, job: object, at_s: float) -> bool:
        work = job.command.passes[job.done]  # type: ignore[attr-defined]
        before = job.removed_m3  # type: ignore[attr-defined]
        struck = real(site, job, at_s)  # type: ignore[arg-type]
        if job.command.tool == "secondary":  # type: ignore[attr-defined]
            half = 0.5 * site.soil.resolution_m  # a removed cell's centre lies inside the box
            overhang = work.swept.inflated(half).volume - work.swept.volume
            need_s = (job.removed_m3 - before - overhang) / rate  # type: ignore[attr-defined]
            if need_s > work.duration_s + 1e-9:
                short.append((need_s, work.duration_s))
        return struck

    monkeypatch.setattr(SimulatedSite, "_complete_pass", spy)
    result = run_world(REPO / "worlds" / f"{world}.yaml", RunConfig(rules="keyhole"))
    assert result.outcome == "exposed" and result.stats.target_exposed_pct >= 95.0
    assert short == []
