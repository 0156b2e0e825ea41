"""`--fault`, `--state` and `--resume` for `rex run` (and the console): defined and applied here."""

from __future__ import annotations

import argparse
from dataclasses import replace
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # faults and the world's types only when a run is made, not for `--help`
    from rex_bt.run.config import RunConfig
    from rex_bt.run.saved import SavedRun
    from rex_bt.world.scenario_types import Scenario, SiteSpec


def add_safety_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the fault-injection and save/resume options."""
    parser.add_argument("--fault", action="append", default=[], metavar="FAULT",
                        help="inject a fault, as in a world file's faults: list "
                             "(stop@300s, person@120s-180s, gas@600s, primary_fault@900s, "
                             "scanner_fault@0s:magnetometer); repeatable")
    parser.add_argument("--state", metavar="FILE", default=None,
                        help="at a halt, save the run's state to FILE (atomically)")
    parser.add_argument("--resume", metavar="STATE", default=None,
                        help="carry on the halted run saved in STATE (its world, strategy, seed)")


def apply_safety_arguments(
    args: argparse.Namespace, scenario: Scenario | None
) -> tuple[Scenario, RunConfig]:
    """The scenario to run (the saved one on --resume) and the run's configuration.

    The configuration takes --strategy (default volume), --rules and --seed (default 0) from
    `args`, with --state; on --resume, the saved run's strategy and seed. There `scenario` is
    the WORLD the user named (None when none was): it, --strategy, --seed and --rules must agree
    with the saved run, since the saved run is what carries on.
    """
    from rex_bt.errors import RexError
    from rex_bt.run.config import DEFAULT_STRATEGY, RunConfig
    from rex_bt.run.state import load_state
    from rex_bt.safety.faults import with_faults
    from rex_bt.sim.site import SimulatedSite

    state_path = args.state or None
    if args.resume:
        saved = load_state(args.resume)
        if args.fault:
            raise RexError("--fault cannot change a resumed run: its faults were saved with it")
        check_resume_agrees(args, saved, scenario)
        # the whole world lives with the saved ground (load_state admits the simulator's only)
        assert isinstance(saved.ground, SimulatedSite)
        return saved.ground.scenario, RunConfig.resuming(saved, state_path)
    if scenario is None:
        raise RexError("a world file is needed unless --resume is given")
    config = RunConfig(strategy=getattr(args, "strategy", None) or DEFAULT_STRATEGY,
                       rules=args.rules, seed=0 if args.seed is None else args.seed,
                       state_path=state_path)
    return with_faults(scenario, args.fault), config


def _same_world(given: SiteSpec, saved: SiteSpec) -> bool:
    """The same world, whatever file it came from and whatever faults were injected into it."""
    try:
        return bool(replace(given, name="", source="", faults=())
                    == replace(saved, name="", source="", faults=()))
    except (ValueError, TypeError):  # a field that does not compare: fall back to the name
        return given.name == saved.name


def check_resume_agrees(args: argparse.Namespace, saved: SavedRun,
                        world: Scenario | None) -> None:
    """Refuse (RexError) a WORLD, --strategy, --seed or --rules other than the saved run's."""
    from rex_bt.errors import RexError
    from rex_bt.knowledge.rulebook import load_rulebook

    where = f"--resume {args.resume}"
    if world is not None and not _same_world(world.spec, saved.ctx.scenario):
        raise RexError(f"{where}: the saved run is of {saved.ctx.scenario.source!r} "
                       f"({saved.ctx.scenario.name}), not {world.source!r}; leave WORLD out")
    strategy = getattr(args, "strategy", None)
    if strategy is not None and strategy != saved.strategy:
        raise RexError(f"{where}: the saved run uses --strategy {saved.strategy}, "
                       f"not {strategy}; leave --strategy out")
    seed = getattr(args, "seed", None)
    if seed is not None and seed != saved.seed:
        raise RexError(f"{where}: the saved run uses --seed {saved.seed}, not {seed}; "
                       "leave --seed out")
    rules = getattr(args, "rules", None)
    if rules is not None and replace(load_rulebook(rules), name="") != replace(
            saved.ctx.knowledge.rules, name=""):
        raise RexError(f"{where}: the saved run uses the rulebook "
                       f"{saved.ctx.knowledge.rules.name!r}, not {rules}; leave --rules out")
