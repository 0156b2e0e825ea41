"""`rex compare [WORLD]`: the three control strategies on one world, as the paper's Figure 3-1."""

from __future__ import annotations

import argparse
import json
import sys
import time
from typing import TYPE_CHECKING, Any

from rex_bt.commands.run import add_run_options, exit_status, resolve_world, shown_result

if TYPE_CHECKING:
    from rex_bt.report.heartbeat import Heartbeat


def register(subparsers: Any) -> None:
    """Add `rex compare`."""
    parser = subparsers.add_parser("compare", help="element vs sequence vs volume (Figure 3-1)",
                                   description=__doc__)
    add_run_options(parser)
    parser.set_defaults(func=run)


def _started(strategy: str, k: int, of: int) -> Heartbeat:
    """A strategy's progress on stderr: a line as it starts, every few seconds, at the end."""
    from rex_bt.report.heartbeat import Heartbeat

    return Heartbeat(sys.stderr, f"rex compare: {strategy} ({k}/{of})", first="running")


def run(args: argparse.Namespace) -> int:
    """Run every strategy, progress on stderr; 0 when all expose and the claims hold, else 1."""
    from rex_bt.report import check_claims, compare_as_json, format_compare, format_duration
    from rex_bt.run.config import STRATEGY_NAMES, RunConfig
    from rex_bt.run.runner import run_scenario
    from rex_bt.world.scenario import load_scenario

    world = resolve_world(args.world)
    scenario = load_scenario(world.path)
    configs = [RunConfig(strategy=name, rules=args.rules, seed=args.seed)
               for name in STRATEGY_NAMES]
    results = []
    for k, config in enumerate(configs, start=1):
        progress = () if args.quiet else (_started(config.strategy, k, len(configs)),)
        start = time.monotonic()
        result = shown_result(run_scenario(scenario, config, listeners=progress), world.shown)
        if progress:
            progress[0].say(f"done: {result.outcome}, sim "
                            f"{format_duration(result.stats.sim_time_s)}, "
                            f"{time.monotonic() - start:.1f} s")
        results.append(result)
    if args.json:
        doc = {"world": world.shown, "seed": args.seed, **compare_as_json(results)}
        print(json.dumps(doc, indent=2, sort_keys=True))
    else:
        print(format_compare(results, paper_rows=world.is_paper_example))
    worked = all(exit_status(r) == 0 for r in results)
    return 0 if worked and all(c.holds for c in check_claims(results)) else 1
