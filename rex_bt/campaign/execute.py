"""Run tasks: one worker function, on a local process pool or a Dask cluster; rows as they end."""

from __future__ import annotations

import multiprocessing
import time
from collections.abc import Iterator, Sequence
from concurrent.futures import Future, ProcessPoolExecutor, as_completed
from dataclasses import fields
from typing import Any

from rex_bt.campaign.plan import Task
from rex_bt.errors import RexError
from rex_bt.results import RunStats

Row = dict[str, Any]
STAT_FIELDS: tuple[str, ...] = tuple(f.name for f in fields(RunStats))
ROW_FIELDS: tuple[str, ...] = (
    "world", "strategy", "rulebook", "seed", "outcome", "reason",
    *STAT_FIELDS, "target_depth_m", "wall_s", "error",
)
ERROR_OUTCOME = "error"


def _base_row(task: Task) -> Row:
    row: Row = dict.fromkeys(ROW_FIELDS)
    row.update(world=task.world, strategy=task.strategy, rulebook=task.rulebook, seed=task.seed)
    return row


def error_row(task: Task, err: BaseException, wall_s: float = 0.0) -> Row:
    """Make the row of a run that failed: outcome `error`, the exception as one line."""
    row = _base_row(task)
    message = " ".join(str(err).split()) or "(no message)"
    row.update(outcome=ERROR_OUTCOME, reason="the run failed", wall_s=round(wall_s, 4),
               error=f"{type(err).__name__}: {message}")
    return row


def target_depth_m(world_path: str) -> float:
    """Read the depth of the target's top face below the surface [m] from the world file."""
    from rex_bt.scenario import load_scenario

    return round(-load_scenario(world_path).target.bounds.hi[2], 4)


def run_task(task: Task) -> Row:
    """Run one task headless and return its row; never raises for a failing run."""
    start = time.perf_counter()
    try:
        from rex_bt.runner import run_world

        depth = target_depth_m(task.world_path)
        result = run_world(task.world_path, strategy=task.strategy, rules=task.rules,
                           seed=task.seed)
        doc = result.as_json()
    except Exception as err:  # one failing run is a row, not the end of the campaign
        return error_row(task, err, time.perf_counter() - start)
    row = _base_row(task)
    row.update(outcome=doc["outcome"], reason=doc["reason"], target_depth_m=depth,
               wall_s=round(time.perf_counter() - start, 4))
    row.update({name: doc["stats"][name] for name in STAT_FIELDS})
    return row


def run_local(tasks: Sequence[Task], workers: int) -> Iterator[Row]:
    """Run on a local process pool of `workers` processes, yielding rows in completion order."""
    if workers < 1:
        raise RexError(f"--workers: expected at least 1, found {workers}")
    if not tasks:
        return
    context = multiprocessing.get_context("forkserver")
    pool = ProcessPoolExecutor(max_workers=min(workers, len(tasks)), mp_context=context)
    try:
        futures: dict[Future[Row], Task] = {pool.submit(run_task, t): t for t in tasks}
        for future in as_completed(futures):
            yield _row_of(future, futures[future])
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


def run_dask(tasks: Sequence[Task], address: str) -> Iterator[Row]:
    """Run on the Dask distributed scheduler at `address`, yielding rows in completion order.

    Its workers must be able to import `rex_bt` (the same install as here).
    """
    try:
        import distributed
    except ImportError as err:
        raise RexError("--scheduler needs Dask: pip install 'dask[distributed]'") from err
    try:
        client = distributed.Client(address, timeout="20s")
    except (OSError, TimeoutError) as err:
        raise RexError(f"--scheduler: cannot reach a Dask scheduler at {address!r}: {err}") from err
    try:
        if not tasks:
            return
        futures = client.map(run_task, list(tasks), pure=False)
        by_key = {f.key: t for f, t in zip(futures, tasks, strict=True)}
        try:
            for future in distributed.as_completed(futures):
                yield _row_of(future, by_key[future.key])
        finally:
            client.cancel(futures)
    finally:
        client.close()


def _row_of(future: Any, task: Task) -> Row:
    """Take the row a finished future holds, or make an error row when its worker died."""
    try:
        return dict(future.result())
    except Exception as err:  # a crashed worker loses one run, not the campaign
        return error_row(task, err)


def run_tasks(tasks: Sequence[Task], *, workers: int, scheduler: str | None) -> Iterator[Row]:
    """Rows of `tasks` in completion order: on Dask if a scheduler is given, else locally."""
    if scheduler:
        return run_dask(tasks, scheduler)
    return run_local(tasks, workers)
