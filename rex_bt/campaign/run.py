"""A whole campaign: plan, skip what is done, run the rest, store, summarise, plot."""

from __future__ import annotations

import hashlib
import os
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from rex_bt.campaign.execute import ERROR_OUTCOME, Row, run_tasks, start_forkserver
from rex_bt.campaign.limits import RunLimits
from rex_bt.campaign.plan import (
    Task,
    build_plan,
    discover_worlds,
    generate_worlds,
    resolve_rulebooks,
)
from rex_bt.campaign.plots import write_plots
from rex_bt.campaign.progress import Mode, Progress
from rex_bt.campaign.store import RowStore, check_manifest, row_key, sort_rows
from rex_bt.campaign.summary import GroupSummary, summarize, write_summary
from rex_bt.errors import RexError
from rex_bt.world.depth_ranges import DepthRange, check_fits


@dataclass(frozen=True)
class CampaignConfig:
    """What `rex campaign` was asked, validated by `run_campaign`."""

    out: Path
    worlds: Path | None = None  # a folder of *.yaml, or ...
    random: int | None = None  # ... this many generated worlds
    seed: int = 0
    obstructions: int = 2
    ground: str = "ideal"  # random worlds' ground (issue 13)
    site_depth: DepthRange | None = None  # random worlds' site depths (issue 24)
    target_depth: DepthRange | None = None  # ... and their targets' axis depths
    movable_truck: bool = False  # random worlds' trucks may re-park (issue 24)
    strategies: tuple[str, ...] = ("element", "sequence", "volume")
    rules: tuple[str, ...] = ()
    workers: int = field(default_factory=lambda: os.cpu_count() or 1)
    scheduler: str | None = None
    resume: bool = False
    progress: Mode = "off"  # stderr: a bar (a terminal), a line every few seconds, or nothing
    plots: bool = True
    limits: RunLimits = field(default_factory=RunLimits)  # each run's ticks, wall time, memory


@dataclass(frozen=True)
class CampaignResult:
    """What a campaign left in its folder."""

    rows: list[Row]  # sorted by key
    ran: int  # runs executed now (the rest were resumed)
    failed: int  # error rows among all rows
    summaries: list[GroupSummary]
    files: list[Path]
    wall_s: float


def check_config(config: CampaignConfig) -> None:
    """Check every argument before anything is written into OUT (a refused campaign leaves none)."""
    if (config.worlds is None) == (config.random is None):
        raise RexError("campaign: expected exactly one of --worlds DIR and --random N")
    if config.obstructions < 0:
        raise RexError(f"--obstructions: expected >= 0, found {config.obstructions}")
    if config.random is not None and config.random < 1:
        raise RexError(f"--random: expected a number of worlds >= 1, found {config.random}")
    if config.out.exists() and not config.out.is_dir():
        raise RexError(f"--out {config.out}: expected a folder, found an existing file")
    if config.random is None and config.movable_truck:
        raise RexError("--movable-truck: expected with --random N, found --worlds")
    if config.random is None and (config.site_depth or config.target_depth):
        raise RexError("--site-depth/--target-depth: expected with --random N, found --worlds")
    if config.target_depth is not None:
        check_fits(config.site_depth or DepthRange(60, 60), config.target_depth)
    if config.worlds is not None:
        discover_worlds(config.worlds)
    resolve_rulebooks(list(config.rules))


def plan_campaign(config: CampaignConfig) -> tuple[Task, ...]:
    """Plan the campaign's tasks, generating the random worlds into OUT/worlds/ when asked."""
    check_config(config)
    if config.worlds is not None:
        worlds = discover_worlds(config.worlds)
    else:
        assert config.random is not None
        worlds = generate_worlds(config.out / "worlds", config.random, config.seed,
                                 config.obstructions, config.ground,
                                 (config.site_depth, config.target_depth),
                                 config.movable_truck)
    return build_plan(worlds, config.strategies, resolve_rulebooks(list(config.rules)),
                      config.seed)


def _manifest(config: CampaignConfig) -> dict[str, Any]:
    return {
        "worlds": str(config.worlds.resolve()) if config.worlds else None,
        "random": config.random,
        "seed": config.seed,
        "obstructions": config.obstructions if config.random is not None else None,
        **({"ground": config.ground} if config.ground != "ideal" else {}),
        **({"site_depth": str(config.site_depth)} if config.site_depth else {}),
        **({"target_depth": str(config.target_depth)} if config.target_depth else {}),
        **({"movable_truck": True} if config.movable_truck else {}),
        "strategies": list(config.strategies),
        "rules": [str(Path(r).resolve()) if Path(r).is_file() else r for r in config.rules],
        # every rulebook the runs used, as the rows name them: shipped by name, or a file and
        # the sha256 of the text the workers were sent
        "rulebooks": [{"name": b.label, "file": b.rules if b.text is not None else None,
                       "sha256": hashlib.sha256(b.text.encode()).hexdigest()
                       if b.text is not None else None}
                      for b in resolve_rulebooks(list(config.rules))],
    }


def planned_runs(config: CampaignConfig) -> int:
    """How many runs the campaign plans, before its worlds exist (for the first progress)."""
    worlds = config.random if config.random is not None else len(
        discover_worlds(config.worlds)) if config.worlds is not None else 0
    return worlds * len(config.strategies) * max(1, len(config.rules))


def run_campaign(config: CampaignConfig,
                 on_row: Callable[[Row], None] | None = None) -> CampaignResult:
    """Run every task of the campaign not already in OUT; write rows, summary and plots."""
    from rex_bt.run.output_paths import check_output_dir

    start = time.monotonic()
    check_config(config)
    check_output_dir("--out", config.out)  # before any run: a folder it can write
    check_manifest(config.out, _manifest(config), config.resume)
    total = planned_runs(config)
    progress = Progress(total, mode=config.progress)
    try:
        progress.start("starting the workers" if config.scheduler is None else "planning")
        if config.scheduler is None:
            start_forkserver()  # the workers' imports, while the worlds are generated here
        progress.set_phase("generating the worlds" if config.random else "planning")
        tasks = plan_campaign(config)
        store = RowStore(config.out)
        planned = {t.key for t in tasks}
        previous = ([r for r in store.existing_rows() if row_key(r) in planned]
                    if config.resume else [])
        done = {row_key(r) for r in previous}
        todo = [t for t in tasks if t.key not in done]
        rows = list(previous)
        progress.total, progress.phase = len(todo), "running"
        store.open(rows)
        try:
            for row in run_tasks(todo, workers=config.workers, scheduler=config.scheduler,
                                 limits=config.limits):
                store.append(row)
                rows.append(row)
                progress.advance(failed=row["outcome"] == ERROR_OUTCOME)
                if on_row is not None:
                    on_row(row)
        finally:
            store.close()
    finally:
        progress.set_phase("")
        progress.close()
    rows = sort_rows(rows)
    store.rewrite(rows)
    summaries = summarize(rows)
    files = [store.csv_path, store.jsonl_path, *write_summary(summaries, config.out)]
    if config.plots:
        files += write_plots(rows, config.out)
    failed = sum(r["outcome"] == ERROR_OUTCOME for r in rows)
    return CampaignResult(rows, len(todo), failed, summaries, files, time.monotonic() - start)
