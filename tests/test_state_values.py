"""A saved run's values are checked again on load, by its world's and rulebook's own loaders."""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path
from typing import Any

import pytest

from rex_bt.knowledge.rulebook import load_rulebook
from rex_bt.run.config import RunConfig
from rex_bt.run.saved import SavedRun
from rex_bt.run.state import StateError, load_state, save_state
from rex_bt.run.state_attrs import ATTRIBUTE_TYPES
from rex_bt.run.state_classes import allowed
from rex_bt.run.state_values import checked_rules, checked_world
from rex_bt.world.scenario import load_scenario, load_scenario_text
from rex_bt.world.worldgen import generate_world_text
from tests.safety_fixtures import WORLD, run_with

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def real_state(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A real saved run: the paper's example stopped at 700 s."""
    state = tmp_path_factory.mktemp("real") / "real.state"
    halted, _ = run_with(["stop@700s"], RunConfig(state_path=state))
    assert halted.outcome == "halted"
    return state


def _set_rules(saved: SavedRun, section: str, **changes: Any) -> None:
    rules = saved.ctx.knowledge.rules
    rules = replace(rules, **{section: replace(getattr(rules, section), **changes)})
    saved.ctx.knowledge.rules = saved.ctx.knowledge.planner.rules = rules


def _set_world(saved: SavedRun, **changes: Any) -> None:
    saved.ground.scenario = replace(saved.ground.scenario, **changes)


def _set_piece(saved: SavedRun, lo_x: float) -> None:
    """The first planned piece still to work, its min x face moved."""
    from rex_bt.strategies import Piece
    from rex_bt.world.geometry import Cuboid

    pieces = saved.ctx.pieces
    first = pieces[0]
    lo = (lo_x, *first.volume.lo[1:])
    box = object.__new__(Cuboid)  # as a file builds it: no __post_init__ check
    object.__setattr__(box, "lo", lo)
    object.__setattr__(box, "hi", first.volume.hi)
    saved.ctx.pieces = [Piece(box, first.heading), *pieces[1:]]


def _tampered(real_state: Path, tmp_path: Path, change: Callable[[SavedRun], None]) -> Path:
    saved = load_state(real_state)
    change(saved)
    return save_state(tmp_path / "tampered.state", saved)


VALUE_CASES: list[tuple[str, Callable[[SavedRun], None], str]] = [
    ("gas alarm NaN", lambda s: _set_rules(s, "health", gas_alarm_ppm=math.nan),
     r"rules\.health\.gas_alarm_ppm: expected a number \(inf or -inf\), found 'nan'"),
    ("gas alarm 0", lambda s: _set_rules(s, "health", gas_alarm_ppm=0.0),
     r"rules\.health\.gas_alarm_ppm: expected a finite number above 0 and at most 1000000"),
    ("infinite tolerance zone", lambda s: _set_rules(s, "tolerance_zone", width_m=math.inf),
     r"rules\.tolerance_zone\.width: expected a length"),
    ("NaN clock", lambda s: setattr(s.ctx, "clock_s", math.nan),
     r"run\.ctx\.clock_s: expected a number \(inf or -inf\), found 'nan'"),
    ("an infinite clock", lambda s: setattr(s.ctx, "clock_s", math.inf),
     r"run\.ctx\.clock_s: expected a finite number at least 0, found inf"),
    ("a NaN joint", lambda s: s.ctx.machine.q.__setitem__(2, math.nan),
     r"machine\.q: expected numbers \(no NaN\)"),
    ("a laser", lambda s: setattr(s.ctx.machine, "tool", "laser"),
     r"Machine\.tool: expected .*scanner.*found str"),
    ("1e-9 m soil cells", lambda s: _set_world(s, soil_resolution_m=1e-9),
     r"scenario\.soil_resolution: expected .*cells"),
    ("seed -1", lambda s: setattr(s, "seed", -1), r"run\.seed: expected a seed"),
    ("ticks -5", lambda s: setattr(s, "ticks", -5), r"run\.ticks: expected a whole number"),
    ("a NaN fault time", lambda s: _set_world(s, faults=(replace(s.ground.scenario.faults[0],
                                                                 at_s=math.nan),)),
     r"faults\[0\]\.at_s: expected a number"),
    ("a fault before the run", lambda s: _set_world(s, faults=(replace(
        s.ground.scenario.faults[0], at_s=-3.0),)),
     r"scenario\.faults\[0\]: expected a fault like"),
    ("another world for the supervisor", lambda s: setattr(
        s.ctx, "scenario", replace(s.ctx.scenario, target_name="water_line")),
     r"run\.ctx\.scenario\.target_name: expected 'gas_main'"),
    ("a soil grid of another size", lambda s: setattr(s.ground.soil, "resolution_m", 0.05),
     r"run\.ground\.soil\.resolution_m: expected 0\.0254"),
]


@pytest.mark.parametrize(("change", "says"), [c[1:] for c in VALUE_CASES],
                         ids=[c[0] for c in VALUE_CASES])
def test_a_value_no_input_could_give_is_refused_naming_its_field(
        real_state: Path, tmp_path: Path, change: Callable[[SavedRun], None], says: str) -> None:
    """NaN alarm, inf zone, NaN clock, a laser, 1e-9 m cells, seed -1, ticks -5...: one line."""
    with pytest.raises(StateError, match=says) as err:
        load_state(_tampered(real_state, tmp_path, change))
    assert "\n" not in str(err.value)


TYPE_CASES: list[tuple[str, Callable[[SavedRun], None], str]] = [
    ("objects = 5", lambda s: setattr(s.ctx.model, "objects", 5),
     r"WorldModel\.objects: expected dict\[str, .*KnownObject\], found int"),
    ("a method shadowed", lambda s: setattr(s.ctx.model, "integrate", 5),
     r"expected only its own fields, found the attribute 'integrate'"),
    ("the blackboard's pieces = 5", lambda s: s.ctx.__setattr__("pieces", 5),
     r"_blackboard\['pieces'\]: expected list"),
    ("the enabled path 'scanner'", lambda s: setattr(s.ctx, "path", "scanner"),
     r"_blackboard_path: expected Literal\['start', 'preplan', 'scan'"),
    ("max_tick_s NaN", lambda s: setattr(s.ctx, "max_tick_s", math.nan),
     r"max_tick_s: expected a number"),
    ("max_tick_s 9", lambda s: setattr(s.ctx, "max_tick_s", 9.0),
     r"max_tick_s: expected a finite number above 0 and at most 5"),
    ("max_tick_s 0", lambda s: setattr(s.ctx, "max_tick_s", 0.0), r"max_tick_s: .*found 0\.0"),
    ("max_tick_s -5", lambda s: setattr(s.ctx, "max_tick_s", -5.0),
     r"max_tick_s: .*found -5\.0"),
    ("a planned piece at 1e300 m", lambda s: _set_piece(s, lo_x=-1e300),
     r"expected a volume inside the site"),
    ("a box inside out", lambda s: _set_piece(s, lo_x=4.0), r"each max above its min"),
    ("a soil array of another shape", lambda s: setattr(
        s.ground.soil, "_removed_by", s.ground.soil._removed_by[:3]), r"soil\._removed_by"),
]


@pytest.mark.parametrize(("change", "says"), [c[1:] for c in TYPE_CASES],
                         ids=[c[0] for c in TYPE_CASES])
def test_a_wrong_type_is_refused_at_load(real_state: Path, tmp_path: Path,
                                         change: Callable[[SavedRun], None], says: str) -> None:
    """Wrong types and tick budgets are refused in one line, before any tick (no spin, no bug)."""
    with pytest.raises(StateError, match=says) as err:
        load_state(_tampered(real_state, tmp_path, change))
    assert "\n" not in str(err.value)


def test_resuming_a_nan_gas_alarm_is_exit_2_in_one_line(real_state: Path,
                                                        tmp_path: Path) -> None:
    """The issue's case: a NaN alarm, resumed into a 2000 ppm leak, is refused, not dug through."""
    def change(saved: SavedRun) -> None:
        _set_rules(saved, "health", gas_alarm_ppm=math.nan)
        faults = (*saved.ground.scenario.faults, replace(saved.ground.scenario.faults[0],
                                                         kind="gas", at_s=800.0,
                                                         detail="2000"))
        _set_world(saved, faults=faults)
        saved.ctx.scenario = saved.ground.scenario.spec
        saved.ctx.safety.schedule.faults = faults  # type: ignore[union-attr]

    state = _tampered(real_state, tmp_path, change)
    done = subprocess.run([sys.executable, "-m", "rex_bt.cli", "run", "--resume", str(state),
                           "--json"], capture_output=True, text=True, cwd=ROOT, check=False,
                          timeout=120, env={**os.environ, "PYTHONPATH": str(ROOT)})
    assert done.returncode == 2, done.stdout[-300:]
    assert done.stderr.count("\n") == 1 and "gas_alarm_ppm" in done.stderr
    assert done.stdout == ""


@pytest.mark.parametrize("world", sorted((ROOT / "worlds").glob("*.yaml")),
                         ids=lambda p: p.stem)
def test_every_shipped_world_reads_back_as_itself(world: Path) -> None:
    """A world written back as a world file loads to the very same scenario (no false refusal)."""
    scenario = load_scenario(world)
    assert checked_world(scenario) is scenario


@pytest.mark.parametrize("seed", range(12))
def test_generated_worlds_read_back_as_themselves(seed: int) -> None:
    """Random worlds (campaign grounds, faults, map offsets) read back exactly too."""
    scenario = load_scenario_text(generate_world_text(seed), f"gen{seed}")
    assert checked_world(scenario) is scenario


@pytest.mark.parametrize("name", ["paper1985", "modern_18in", "improved", "keyhole"])
def test_every_shipped_rulebook_reads_back_as_itself(name: str) -> None:
    """A rulebook written back and parsed by the loader is the same rulebook."""
    rules = load_rulebook(name)
    assert checked_rules(rules, "rules") is rules


def _attributes_by_class(doc: Any, out: dict[str, set[str]]) -> None:
    if isinstance(doc, dict):
        if "$obj" in doc:
            out.setdefault(doc["$obj"], set()).update(doc["attrs"])
        for value in doc.values():
            _attributes_by_class(value, out)
    elif isinstance(doc, list):
        for value in doc:
            _attributes_by_class(value, out)


@pytest.mark.parametrize(("strategy", "rules"), [("element", "paper1985"),
                                                 ("sequence", "keyhole"), ("volume", "keyhole")])
def test_the_attribute_table_lists_what_real_saved_runs_hold(strategy: str, rules: str,
                                                             tmp_path: Path) -> None:
    """Real saved runs hold exactly the listed attributes (or rely on a class default)."""
    found: dict[str, set[str]] = {}
    for at_s in (150, 700):
        state = tmp_path / f"{at_s}.state"
        run_with([f"stop@{at_s}s"], RunConfig(strategy=strategy, rules=rules, state_path=state))
        _attributes_by_class(json.loads(state.read_text()), found)
        load_state(state)
    listed = {name: attrs for name, attrs in found.items() if name in ATTRIBUTE_TYPES}
    assert len(listed) >= 12, sorted(found)
    for name, attrs in listed.items():
        table = set(ATTRIBUTE_TYPES[name])
        assert attrs <= table, (name, attrs - table)
        assert all(hasattr(allowed()[name], a) for a in table - attrs), name  # class defaults


def test_the_resume_checks_the_paper_world_file_too() -> None:
    """The paper's own world (a real file, feet and inches) reads back as itself."""
    scenario = load_scenario(WORLD)
    assert checked_world(scenario) is scenario


ABOVE_GROUND = """
name: above
units: ft
site: {length_x: 5, width_y: 5, depth: 5}
objects:
  - {name: gas_main, role: target, material: steel, map: {uncertainty: 3 in},
     two_point: {from: [0, 3, 4], to: [5, 3, 4], section: [4 in, 4 in]}}
  - {name: kerb, role: obstruction, material: concrete,
     two_point: {from: [1.3, 0, 0.05], to: [1.3, 5, 0.05], section: [5 in, 7 in]}}
map_only:
  - {name: ghost, material: steel, uncertainty: 1 in,
     two_point: {from: [3.7, 0, -0.1], to: [3.7, 5, -0.1], section: [3 in, 3 in]}}
"""


def test_objects_standing_above_the_ground_read_back_too() -> None:
    """A kerb and a map record above the surface (only two_point can say so) are not refused."""
    scenario = load_scenario_text(ABOVE_GROUND, "above.yaml")
    assert scenario.objects[1].bounds.hi[2] > 0 and scenario.map_only[0].bounds.hi[2] > 0
    assert checked_world(scenario) is scenario


MUTATIONS = 120  # about 10 s; each a real saved run with one to three nodes replaced
_ODD_VALUES: list[Any] = [
    None, True, 0, -1, 2**70, 1.5, -1e300, 1e-9, "", "laser", [], {}, {"$float": "inf"},
    {"$float": "-inf"}, {"$tuple": []}, {"$tuple": [1, 2]}, {"$list": [], "id": 10**9},
    {"$dict": [], "id": 10**9 + 1}, {"$ref": [0]}, {"$nd": ["<f8"], "shape": [1], "b64": ""},
    {"$obj": "rex_bt.record.tally.Tally", "id": 10**9 + 2, "attrs": {"clips": 0, "extensions": 0}},
]


def _paths(node: Any, path: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    out = [path]
    if isinstance(node, dict):
        for key, value in node.items():
            out.extend(_paths(value, (*path, key)))
    elif isinstance(node, list):
        for i, value in enumerate(node):
            out.extend(_paths(value, (*path, i)))
    return out


def test_mutated_real_states_load_or_are_refused_in_one_line(real_state: Path,
                                                             tmp_path: Path) -> None:
    """Random nodes of a real state replaced: refused in one line, or resumed to an end; no bug."""
    import random

    from rex_bt.run.runner import run_scenario

    text = real_state.read_text()
    paths = [p for p in _paths(json.loads(text)["run"]) if p]
    rng = random.Random(22)
    loaded = 0
    for _ in range(MUTATIONS):
        doc = json.loads(text)
        for path in rng.sample(paths, rng.choice((1, 1, 2, 3))):
            parent = doc["run"]
            try:
                for key in path[:-1]:
                    parent = parent[key]
                parent[path[-1]] = rng.choice(_ODD_VALUES)
            except (KeyError, IndexError, TypeError):  # an earlier change removed the way
                continue
        state = tmp_path / "m.state"
        state.write_text(json.dumps(doc))
        try:
            saved = load_state(state)
        except StateError as err:
            assert "\n" not in str(err)
            continue
        loaded += 1  # what loads runs to an end under strict mode (a bug would propagate)
        result = run_scenario(saved.ground.scenario, RunConfig(
            strategy=saved.strategy, seed=saved.seed, resume=saved, max_ticks=saved.ticks + 2000))
        json.dumps(result.as_json(), allow_nan=False)
    assert 0 < loaded < MUTATIONS


def test_a_realistic_grounds_state_file_loads(tmp_path: Path) -> None:
    """A run on a realistic ground (its seed keyed by the world's name) saves and loads back."""
    from rex_bt.run.runner import run_scenario
    from rex_bt.safety.faults import with_faults

    state = tmp_path / "twin.state"
    scenario = with_faults(load_scenario(ROOT / "worlds" / "twin_lines.yaml"), ["stop@300s"])
    assert run_scenario(scenario, RunConfig(state_path=state)).outcome == "halted"
    assert load_state(state).ground._seed != 0  # not the run's seed, and still accepted
