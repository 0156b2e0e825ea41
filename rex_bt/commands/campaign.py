"""`rex campaign`: every world x strategy x rulebook, headless and in parallel, summarised."""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path
from typing import Any

from rex_bt.campaign.limits import HARD_GRACE_S, RunLimits
from rex_bt.campaign.plan import parse_strategies
from rex_bt.campaign.progress import Mode
from rex_bt.commands.arg_types import SEED, add_depth_ranges, positive, rules_help, whole
from rex_bt.errors import RexError
from rex_bt.run.config import STRATEGY_NAMES


def _strategies(text: str) -> tuple[str, ...]:
    """parse_strategies as an argparse type: its error becomes a one-line usage error."""
    try:
        return parse_strategies(text)
    except RexError as err:
        raise argparse.ArgumentTypeError(str(err).removeprefix("--strategies: ")) from None


def register(subparsers: Any) -> None:
    """Add the `campaign` parser."""
    p = subparsers.add_parser(
        "campaign",
        help="run many worlds under each strategy and rulebook; summary and plots",
        description="Run every combination of worlds, strategies and rulebooks headless, in "
        "parallel (local processes, or a Dask cluster with --scheduler), writing runs.csv, "
        "runs.jsonl, summary.csv, summary.md and PNG plots into --out.",
        epilog="A run over its limit of ticks, wall time or memory (--run-ticks, --run-wall-s, "
        "--run-memory-mb; not wall time or memory on Dask) is an error row naming the limit, "
        "and the campaign goes on. Exit status: 0 every run finished, 1 some runs failed (error "
        "rows), 2 bad input.",
    )
    source = p.add_mutually_exclusive_group(required=True)
    source.add_argument("--worlds", type=Path, metavar="DIR", help="a folder of *.yaml worlds")
    source.add_argument("--random", type=whole(1, 100_000, "a number of worlds"), metavar="N",
                        help="N random worlds from generator seeds S..S+N-1, into OUT/worlds/")
    p.add_argument("--seed", type=SEED, default=0, metavar="S",
                   help="first generator seed, and the seed of every run (default 0)")
    p.add_argument("--obstructions", type=whole(0, 50), default=2, metavar="K",
                   help="obstructions per random world (default 2)")
    p.add_argument("--ground", choices=("ideal", "realistic"), default="ideal",
                   help="random worlds' ground: ideal (default) or realistic (issue 13)")
    add_depth_ranges(p)
    p.add_argument("--strategies", type=_strategies, default=STRATEGY_NAMES,
                   metavar="LIST", help="comma-separated, default " + ",".join(STRATEGY_NAMES))
    p.add_argument("--rules", nargs="+", action="extend", default=[], metavar="FILE",
                   help=rules_help().replace("a rulebook YAML file or a shipped name",
                                             "rulebook files or shipped names"))
    p.add_argument("--workers", type=whole(1, 256), default=os.cpu_count() or 1, metavar="K",
                   help="local worker processes (default: the number of cores)")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="run on this Dask distributed scheduler, e.g. tcp://scheduler-host:8786")
    p.add_argument("--out", type=Path, required=True, metavar="DIR", help="output folder")
    p.add_argument("--resume", action="store_true",
                   help="keep the finished rows in --out and run only the missing ones")
    p.add_argument("--progress", action="store_true",
                   help="draw the progress bar even when stderr is not a terminal (there, by "
                        "default, a progress line every few seconds)")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")
    p.add_argument("--no-plots", dest="plots", action="store_false", help="skip the PNG plots")
    limits = RunLimits()
    p.add_argument("--run-ticks", type=whole(1, 10_000_000), default=limits.ticks, metavar="N",
                   help=f"each run's limit of simulated ticks (default {limits.ticks})")
    p.add_argument("--run-wall-s", type=positive(0.0, 86_400.0, "s"), default=limits.wall_s,
                   metavar="S", help=f"each run's limit of wall time [s] (default "
                   f"{limits.wall_s:g}); a run deaf to it is killed {HARD_GRACE_S:g} s later")
    p.add_argument("--run-memory-mb", type=positive(0.0, 1_048_576.0, "MB"),
                   default=limits.memory_mb, metavar="MB",
                   help=f"each run's limit of memory [MB]: how far its process's address space "
                   f"may grow (default {limits.memory_mb:g})")
    p.add_argument("--strict", action="store_true",
                   help="a run failing on a bug (not a RexError) ends the campaign with its "
                        "traceback instead of an error row")
    p.set_defaults(func=run)


def _progress_mode(args: argparse.Namespace) -> Mode:
    """A bar on a terminal (or with --progress), lines off one, nothing with --quiet."""
    if args.quiet:
        return "off"
    return "bar" if args.progress or sys.stderr.isatty() else "lines"


def run(args: argparse.Namespace) -> int:
    """Run the campaign, print the summary table and where the files are; 1 if any run failed."""
    from rex_bt.campaign.run import CampaignConfig, run_campaign
    from rex_bt.campaign.summary import summary_markdown

    if args.out.exists() and not args.out.is_dir():
        raise RexError(f"--out {args.out}: expected a folder (new or a campaign's), "
                       "found an existing file")
    if args.strict:  # read by every run, in the workers too (they inherit the environment)
        from rex_bt.errors import STRICT_ENV

        os.environ[STRICT_ENV] = "1"
    config = CampaignConfig(
        out=args.out, worlds=args.worlds, random=args.random, seed=args.seed,
        obstructions=args.obstructions, ground=args.ground,
        site_depth=args.site_depth, target_depth=args.target_depth,
        movable_truck=args.movable_truck,
        strategies=tuple(args.strategies),
        rules=tuple(args.rules), workers=args.workers, scheduler=args.scheduler,
        resume=args.resume, progress=_progress_mode(args), plots=args.plots,
        limits=RunLimits(args.run_ticks, args.run_wall_s, args.run_memory_mb),
    )
    result = run_campaign(config)
    print(summary_markdown(result.summaries))
    resumed = len(result.rows) - result.ran
    print(f"{len(result.rows)} runs ({result.ran} now, {resumed} resumed, {result.failed} failed) "
          f"in {result.wall_s:.1f} s; files in {args.out}:")
    for path in result.files:
        print(f"  {path}")
    return 1 if result.failed else 0

