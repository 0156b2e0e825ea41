"""A saved run's values re-checked before it carries on, with the checks its inputs had.

`state_codec` refuses a file that is not a graph of REX's classes with fields of the right types;
what remains is values no input could have given. Each is checked by the same code that checks
that input, never by a second copy of its ranges:

- the world (`ground.scenario`), written back as a world file and read by the world loader
  (`state_world`), must load and give the saved scenario; the supervisor's copy (`ctx.scenario`)
  must be its spec;
- the rulebook, written back and parsed by the rulebook loader (`rulebook_document`), likewise;
  the planner's is the knowledge's, whether or not `--rules` is given on resume;
- the strategy and seed by `check_strategy` and `--seed`'s type; the ticks from 0 to the tick
  limit; `max_tick_s` above 0 and at most `MAX_TICK_S`; the clocks and overhead finite and >= 0;
- what a run builds from its world and rulebook (the soil grid and the truth in it, the clutter,
  the exposure shell and floor, the machine's rates and site box, the planner's tool sizes) must
  be what `build_context` builds from the checked ones; the arm's `q` a finite configuration.

Any mismatch is a StateError naming the field and what was expected.
"""

from __future__ import annotations

import math
import re
from dataclasses import replace
from typing import TYPE_CHECKING, Any

import numpy as np
import yaml

from rex_bt.errors import RexError, RulebookError, WorldFileError
from rex_bt.knowledge.rulebook import Rulebook, parse_rulebook, rulebook_document
from rex_bt.record.bounds import MAX_TICKS
from rex_bt.run.config import RunConfig, check_seed, check_strategy, check_tick_budget
from rex_bt.run.state_classes import StateError
from rex_bt.run.state_world import scenario_document
from rex_bt.sim.site import SimulatedSite
from rex_bt.sim.soil import TOOL_CODES
from rex_bt.world.geometry import Cuboid
from rex_bt.world.scenario import load_scenario_text
from rex_bt.world.scenario_types import Scenario

if TYPE_CHECKING:
    from rex_bt.run.saved import SavedRun

_LINE = re.compile(r"^[^:]*:\d+: ")  # "source:line: " of a loader's message (our own document)
BOUNDS_TOLERANCE_M = 1e-9  # a two-point object's faces, rounded on the way back
PLAN_TOLERANCE_M = 1e-6  # a planned volume's faces past the site's (float sums of clips)


def _dump(doc: dict[str, Any], where: str) -> str:
    try:
        return yaml.safe_dump(doc, sort_keys=False)
    except yaml.YAMLError as err:
        raise StateError(f"{where}: expected plain numbers and strings, found "
                         f"{str(err).splitlines()[0][:80]}") from None


def checked_world(scenario: Scenario) -> Scenario:
    """The saved world as the world loader reads it back (StateError when it refuses it).

    Args:
        scenario: the saved ground's world.

    Returns:
        The world as the loader reads it back.

    Raises:
        StateError: the world loader refuses it.
    """
    where = "run.ground.scenario"
    try:
        loaded = load_scenario_text(_dump(scenario_document(scenario), where), where)
    except WorldFileError as err:
        raise StateError(f"{where}.{err.field}: expected {err.expected}, found {err.found} "
                         "(the world loader's check)") from None
    _same(_with_bounds_of(replace(loaded, source=scenario.source), scenario), scenario, where)
    return scenario


def _with_bounds_of(loaded: Scenario, saved: Scenario) -> Scenario:
    """`loaded`, each object's bounds the saved ones where they agree to 1e-9 m.

    An object above the ground is written as a two-point object, whose faces come back
    rounded; every other value must come back bit for bit.
    """
    def close(a: Cuboid, b: Cuboid) -> bool:
        return all(abs(u - v) <= BOUNDS_TOLERANCE_M
                   for u, v in zip((*a.lo, *a.hi), (*b.lo, *b.hi), strict=True))

    if len(loaded.objects) != len(saved.objects) or len(loaded.map_only) != len(saved.map_only):
        return loaded
    objects = tuple(replace(o, bounds=s.bounds) if close(o.bounds, s.bounds) else o
                    for o, s in zip(loaded.objects, saved.objects, strict=True))
    records = tuple(replace(r, bounds=s.bounds) if close(r.bounds, s.bounds) else r
                    for r, s in zip(loaded.map_only, saved.map_only, strict=True))
    return replace(loaded, objects=objects, map_only=records)


def checked_rules(rules: Rulebook, where: str) -> Rulebook:
    """The saved rulebook as the rulebook loader reads it back (StateError when it refuses it).

    Args:
        rules: the saved rulebook.
        where: its path in the document, for the message.

    Returns:
        The rulebook as the loader reads it back.

    Raises:
        StateError: the rulebook loader refuses it.
    """
    try:
        loaded = parse_rulebook(_dump(rulebook_document(rules), where), where)
    except RulebookError as err:
        message = _LINE.sub("", str(err))
        raise StateError(f"{where}.{message} (the rulebook loader's check)") from None
    _same(replace(loaded, source=rules.source), rules, where)
    return rules


def _same(expected: object, saved: object, where: str) -> None:
    """Refuse `saved` unless it equals `expected`, naming the first field that differs."""
    if _equal(expected, saved):
        return
    fields = getattr(expected, "__dataclass_fields__", None)
    if fields is not None and type(saved) is type(expected):
        for name in fields:
            _same(getattr(expected, name), getattr(saved, name), f"{where}.{name}")
    elif isinstance(expected, tuple | list) and isinstance(saved, tuple | list) and len(
            expected) == len(saved):
        for i, (a, b) in enumerate(zip(expected, saved, strict=True)):
            _same(a, b, f"{where}[{i}]")
    raise StateError(f"{where}: expected {_short(expected)} (what its world and rulebook "
                     f"give), found {_short(saved)}")


def _equal(a: object, b: object) -> bool:
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return (isinstance(a, np.ndarray) and isinstance(b, np.ndarray)
                and a.dtype == b.dtype and a.shape == b.shape and bool(np.array_equal(a, b)))
    if isinstance(a, tuple) and isinstance(b, tuple):
        return len(a) == len(b) and all(_equal(x, y) for x, y in zip(a, b, strict=True))
    try:
        return bool(a == b)
    except (ValueError, TypeError):  # a field holding arrays: compare them one by one
        fields = getattr(a, "__dataclass_fields__", None)
        return fields is not None and type(a) is type(b) and all(
            _equal(getattr(a, n), getattr(b, n)) for n in fields)


def _short(value: object) -> str:
    if isinstance(value, np.ndarray):
        return f"an array {value.dtype}{list(value.shape)}"
    return repr(value)[:60]


def _number(where: str, value: float, lo: float, hi: float) -> None:
    """Refuse a number outside [lo, hi] (NaN and inf always): one line naming it."""
    if not (math.isfinite(value) and lo <= value <= hi):
        high = "" if math.isinf(hi) else f" and at most {hi:g}"
        raise StateError(f"{where}: expected a finite number at least {lo:g}{high}, "
                         f"found {value!r}")


def check_header(saved: SavedRun) -> None:
    """The strategy, seed and ticks, with the checks `--strategy` and `--seed` have.

    Args:
        saved: the loaded run.

    Raises:
        StateError: a bad strategy, seed or tick count.
    """
    try:
        check_strategy(saved.strategy)
    except RexError as err:
        raise StateError(f"run.strategy: {err}") from None
    try:
        check_seed(saved.seed, "run.seed")
    except RexError as err:
        raise StateError(str(err)) from None
    if not 0 <= saved.ticks <= MAX_TICKS:
        raise StateError(f"run.ticks: expected a whole number from 0 to {MAX_TICKS}, "
                         f"found {saved.ticks}")


def check_saved(saved: SavedRun) -> None:
    """Refuse (StateError, one line) a saved run whose values its inputs' checks would refuse.

    Args:
        saved: the loaded run.

    Raises:
        StateError: a value its world, rulebook or ground could not have.
    """
    from rex_bt.record.events import EventBus
    from rex_bt.run.build import build_context

    check_header(saved)
    ctx, ground = saved.ctx, saved.ground
    if not isinstance(ground, SimulatedSite):  # the attribute types admit no other ground
        raise StateError(f"run.ground: expected the simulated ground, "
                         f"found {type(ground).__name__}")
    scenario = checked_world(ground.scenario)
    rules = checked_rules(ctx.knowledge.rules, "run.ctx.knowledge.rules")
    if ctx.knowledge.planner.rules is not rules:
        checked_rules(ctx.knowledge.planner.rules, "run.ctx.knowledge.planner.rules")
        _same(rules, ctx.knowledge.planner.rules, "run.ctx.knowledge.planner.rules")
    _same(scenario.spec, ctx.scenario, "run.ctx.scenario")
    try:
        check_tick_budget(ctx.max_tick_s, "run.ctx.max_tick_s")
    except RexError as err:
        raise StateError(str(err)) from None
    _number("run.ctx.clock_s", ctx.clock_s, 0.0, math.inf)
    _number("run.ground._now_s", ground._now_s, 0.0, math.inf)
    _number("run.ctx.bus.t_s", ctx.bus.t_s, 0.0, math.inf)
    if ctx.halt_overhead_s is not None:
        _number("run.ctx.halt_overhead_s", ctx.halt_overhead_s, 0.0, math.inf)
    if math.isnan(ctx.min_planned_clearance_m):
        raise StateError("run.ctx.min_planned_clearance_m: expected a number, found nan")
    for i, event in enumerate(ctx.bus.events):
        _number(f"run.ctx.bus.events[{i}].t_s", event.t_s, 0.0, math.inf)
    _same(scenario.site.bounds, ctx.model.site, "run.ctx.model.site")
    _check_plans(ctx)
    # what a run builds from its world and rulebook, built again from the checked ones
    fresh, site = build_context(scenario, RunConfig(strategy=saved.strategy, rules=rules,
                                                    seed=saved.seed), EventBus())
    _check_ground(saved, ground, site)
    machine, new = ctx.machine, fresh.machine
    for name in ("site_box", "tool_change_s", "sweep_speed_m_s", "rates", "blend_waypoints",
                 "find_grazes", "serpentine", "cut_while_moving"):
        _same(getattr(new, name), getattr(machine, name), f"run.ctx.machine.{name}")
    _same(fresh.knowledge.planner.tools, ctx.knowledge.planner.tools,
          "run.ctx.knowledge.planner.tools")
    q_stow = np.asarray(new.arm.q_stow)
    if machine.q.shape != q_stow.shape or not np.all(np.isfinite(machine.q)):
        raise StateError(f"run.ctx.machine.q: expected {q_stow.size} finite joint values, "
                         f"found {_short(machine.q)}")
    saved.ctx.machine.arm = new.arm


def _check_plans(ctx: Any) -> None:
    """Every cuboid the supervisor holds is a box; every volume it plans or commands is in the site.

    The planners clip what they plan to the site, so a planned piece, decision, domain or command
    outside it (or a box with a face at 1e300 m) is no saved run's: the tools' local planners
    would be handed it.
    """
    from py_trees.blackboard import Blackboard

    site = ctx.model.site
    prefix = ctx.blackboard_ns + "/"
    board = {k: v for k, v in Blackboard.storage.items() if k.startswith(prefix)}
    seen: set[int] = set()
    stack: list[tuple[object, str]] = [
        (ctx.model, "run.ctx.model"), (ctx.knowledge, "run.ctx.knowledge"),
        (ctx.interrupted, "run.ctx.interrupted"), (board, "run.ctx (blackboard)")]
    while stack:
        obj, where = stack.pop()
        if obj is None or isinstance(obj, str | int | float | np.ndarray) or id(obj) in seen:
            continue
        seen.add(id(obj))
        if isinstance(obj, Cuboid):
            _box(obj, where)
            continue
        planned = _planned_volume(obj)
        if planned is not None and not _inside(planned, site):
            raise StateError(f"{where}: expected a volume inside the site {site.as_dict()}, "
                             f"found {planned.as_dict()}"[:200])
        if isinstance(obj, dict):
            stack.extend((v, f"{where}[{k!r}]") for k, v in obj.items())
        elif isinstance(obj, list | tuple | set | frozenset):
            stack.extend((v, f"{where}[{i}]") for i, v in enumerate(obj))
        elif hasattr(obj, "__dict__"):
            stack.extend((v, f"{where}.{k}") for k, v in vars(obj).items())


def _planned_volume(obj: object) -> Cuboid | None:
    """The volume of a planned piece, decision, domain or command (None for anything else)."""
    from rex_bt.interface import ScanCommand, WorkCommand
    from rex_bt.knowledge.decisions import Decision
    from rex_bt.strategies import Piece
    from rex_bt.world_model.objects import Domain

    if isinstance(obj, Piece | WorkCommand):
        return obj.volume
    if isinstance(obj, ScanCommand):
        return obj.domain
    if isinstance(obj, Decision):
        return obj.domain
    if isinstance(obj, Domain):
        return obj.region
    return None


def _box(box: Cuboid, where: str) -> None:
    values = (*box.lo, *box.hi)
    if len(values) != 6 or not all(math.isfinite(v) for v in values) or any(
            hi < lo - PLAN_TOLERANCE_M for lo, hi in zip(box.lo, box.hi, strict=True)):
        raise StateError(f"{where}: expected a box with finite faces, each max above its min, "
                         f"found {box.lo} .. {box.hi}"[:200])


def _inside(volume: Cuboid, site: Cuboid) -> bool:
    return all(s_lo - PLAN_TOLERANCE_M <= lo and hi <= s_hi + PLAN_TOLERANCE_M
               for lo, hi, s_lo, s_hi in zip(volume.lo, volume.hi, site.lo, site.hi,
                                             strict=True))


def _check_ground(saved: SavedRun, ground: SimulatedSite, site: Any) -> None:
    """The saved ground's world-made parts equal a new ground's; its progress fits its grid."""
    if ground._seed != site._seed:  # a realistic ground keys its seed by the world's name too
        raise StateError(f"run.ground._seed: expected {site._seed} (from the run's seed "
                         f"{saved.seed}), found {ground._seed}")
    for name in ("physics", "clutter", "floor"):
        _same(getattr(site, name), getattr(ground, name), f"run.ground.{name}")
    _same(site.truth.objects, ground.truth.objects, "run.ground.truth.objects")
    _same(site.exposure_shell.count, ground.exposure_shell.count,
          "run.ground.exposure_shell.count")
    _same(site.exposure_shell.cells, ground.exposure_shell.cells,
          "run.ground.exposure_shell.cells")
    soil, new = ground.soil, site.soil
    for name in ("resolution_m", "origin_m", "bounds", "shape", "cell_volume_m3", "_object_id"):
        _same(getattr(new, name), getattr(soil, name), f"run.ground.soil.{name}")
    removed = soil._removed_by
    if removed.dtype != new._removed_by.dtype or removed.shape != new._removed_by.shape or (
            removed.size and int(removed.max()) > max(TOOL_CODES.values())):
        codes = ", ".join(str(c) for c in (0, *TOOL_CODES.values()))
        raise StateError(f"run.ground.soil._removed_by: expected a {new._removed_by.dtype} "
                         f"array {list(new._removed_by.shape)} of {codes}, found "
                         f"{_short(removed)}")
    counts = {code: int(np.count_nonzero(removed == code)) for code in TOOL_CODES.values()}
    if soil._removed_cells != counts:  # the grid's own tally of what each tool removed
        raise StateError(f"run.ground.soil._removed_cells: expected {counts} (the grid's "
                         f"removed cells by tool), found {_short(soil._removed_cells)}")
