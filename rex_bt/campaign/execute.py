"""Run tasks: one worker function, on a local process pool or a Dask cluster; rows as they end."""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import signal
import threading
import time
from collections import deque
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import fields
from functools import partial
from multiprocessing import forkserver
from types import FrameType
from typing import TYPE_CHECKING, Any

from rex_bt.campaign.limits import RunLimitError, RunLimits, run_limited
from rex_bt.campaign.plan import Task, world_seed_of
from rex_bt.errors import RexError, project_errors, strict_mode
from rex_bt.record.results import RunStats
from rex_bt.run.lifetime import PARENT_ENV

if TYPE_CHECKING:
    from rex_bt.world.scenario_types import Scenario

Row = dict[str, Any]
# a campaign's runs are never resumed, so halt_overhead_s is no column of theirs; the tools'
# shares are a mapping, kept in a row only when its world carries more than the paper's tools
STAT_FIELDS: tuple[str, ...] = tuple(f.name for f in fields(RunStats)
                                     if f.name not in ("halt_overhead_s", "removed_pct_by_tool"))
# the world's own columns: its ground's sensing model, its obstructions and its generator seed
# (`seed` is the run's sensor-noise seed, the campaign's on every row)
WORLD_FIELDS: tuple[str, ...] = ("world_seed", "ground", "obstructions")
# beside `outcome`: the true object a strike hit, and the identity confidence of the exposure
OUTCOME_FIELDS: tuple[str, ...] = ("struck_object", "exposure_confidence")
TOOL_SHARES = "removed_pct_by_tool"
ROW_FIELDS: tuple[str, ...] = (
    "world", *WORLD_FIELDS, "strategy", "rulebook", "seed", "outcome", "reason",
    *STAT_FIELDS, *OUTCOME_FIELDS, "target_depth_m", "wall_s", "error",
)
ERROR_OUTCOME = "error"


def _base_row(task: Task) -> Row:
    row: Row = dict.fromkeys(ROW_FIELDS)
    row.update(world=task.world, strategy=task.strategy, rulebook=task.rulebook, seed=task.seed,
               world_seed=world_seed_of(task.world_text))
    return row


def world_columns(scenario: Scenario) -> Row:
    """The world's columns a loaded scenario gives: its ground and how many obstructions."""
    return {"ground": scenario.physics.sensing,
            "obstructions": sum(o.role != "target" for o in scenario.objects)}


def outcome_columns(doc: dict[str, Any]) -> Row:
    """The outcome's columns from a result's JSON: what was struck, how sure the exposure is."""
    strike, evidence = doc.get("strike"), doc.get("exposure_evidence")
    return {"struck_object": strike.get("true_object") if isinstance(strike, dict) else None,
            "exposure_confidence": evidence.get("confidence")
            if isinstance(evidence, dict) and evidence.get("seen") else None}


def error_row(task: Task, err: BaseException | str, wall_s: float = 0.0) -> Row:
    """Make the row of a run that failed: outcome `error`, the exception as one line."""
    row = _base_row(task)
    reason = err.reason if isinstance(err, RunLimitError) else "the run failed"
    if isinstance(err, BaseException):
        message = " ".join(str(err).split()) or "(no message)"
        err = f"{type(err).__name__}: {message}"
    row.update(outcome=ERROR_OUTCOME, reason=reason, wall_s=round(wall_s, 4), error=err)
    return row


def run_task(task: Task, limits: RunLimits | None = None) -> Row:
    """Run one task headless under `limits` and return its row; never raises for a failing run.

    A run over a limit is an error row naming it (RunLimitError).
    """
    start = time.perf_counter()
    world: Row = {}
    try:
        from rex_bt.knowledge.rulebook import load_rulebook
        from rex_bt.run.config import RunConfig
        from rex_bt.world.scenario import load_scenario, load_scenario_text

        scenario = (load_scenario(task.world_path) if task.world_text is None
                    else load_scenario_text(task.world_text, task.world_path))
        world = world_columns(scenario)
        rules = load_rulebook(task.rules, text=task.rules_text)  # parsed as the file would be
        result = run_limited(scenario, RunConfig(strategy=task.strategy, rules=rules,
                                                 seed=task.seed), limits or RunLimits())
        doc = result.as_json()
    except Exception as err:  # one failing run is a row, not the end of the campaign
        if strict_mode() and not isinstance(err, project_errors()):
            raise  # --strict: a bug ends the campaign with its traceback
        return {**error_row(task, err, time.perf_counter() - start), **world}
    row = _base_row(task)
    row.update(world, **outcome_columns(doc))
    row.update(outcome=doc["outcome"], reason=doc["reason"],
               target_depth_m=round(-scenario.target.bounds.hi[2], 4),
               wall_s=round(time.perf_counter() - start, 4))
    row.update({name: doc["stats"][name] for name in STAT_FIELDS})
    if TOOL_SHARES in doc["stats"]:
        row[TOOL_SHARES] = doc["stats"][TOOL_SHARES]
    return row


# the forkserver imports these before it forks any worker: the guard first, then a run's modules
FORKSERVER_PRELOAD = ("rex_bt.campaign.forkserver_guard", "rex_bt.campaign.preload")


def start_forkserver() -> None:
    """Start the workers' forkserver now, so that its imports overlap the campaign's planning.

    Idempotent; the environment it sees (REX_PARENT_PID, --strict) is what every worker gets.
    """
    os.environ[PARENT_ENV] = str(os.getpid())  # read by the forkserver's preload
    multiprocessing.set_forkserver_preload(list(FORKSERVER_PRELOAD))
    forkserver.ensure_running()


def _pool(workers: int) -> ProcessPoolExecutor:
    """Forkserver workers that die with the campaign, even on SIGKILL.

    A PR_SET_PDEATHSIG chain: the forkserver with this process, each worker with the forkserver
    (see `forkserver_guard`). The server holds a run's modules already imported (`preload`), so a
    new worker starts in milliseconds.
    """
    start_forkserver()
    return ProcessPoolExecutor(max_workers=workers,
                               mp_context=multiprocessing.get_context("forkserver"))


def _kill_workers(pool: ProcessPoolExecutor) -> None:
    """End the pool's worker processes now (the campaign is being stopped)."""
    processes: dict[int, Any] = getattr(pool, "_processes", None) or {}
    for process in list(processes.values()):
        with contextlib.suppress(Exception):
            process.kill()


@contextlib.contextmanager
def _sigterm_exits() -> Iterator[None]:
    """SIGTERM raises SystemExit in the main thread, so the pool is cleaned up on the way out."""
    def _exit(signum: int, frame: FrameType | None) -> None:
        raise SystemExit(128 + signum)

    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGTERM, _exit)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


Work = Callable[[Task], Row]


def run_local(tasks: Sequence[Task], workers: int, limits: RunLimits | None = None,
              work: Work | None = None) -> Iterator[Row]:
    """Run on a local process pool of `workers` processes, yielding rows in completion order.

    At most `workers` runs are in flight, so when a run kills its process (a native crash) only
    those few are suspects: each is retried alone, and the one that dies alone is an error row.
    Each run holds `limits` itself; one still running `grace_s` past its wall limit (stuck
    in native code, deaf to its alarm) is an error row, and the pool is replaced: the runs it
    held with it go back to the front of the queue. `work` replaces run_task (tests).
    """
    if workers < 1:
        raise RexError(f"--workers: expected at least 1, found {workers}")
    limits = limits or RunLimits()
    with _sigterm_exits():
        yield from _run_local(deque(tasks), workers, limits,
                              work or partial(run_task, limits=limits))


def _overdue(started: dict[Future[Row], float], limits: RunLimits) -> list[Future[Row]]:
    now = time.monotonic()
    return [f for f, t0 in started.items() if now - t0 > limits.wall_s + limits.grace_s]


def _run_local(queue: deque[Task], workers: int, limits: RunLimits, work: Work) -> Iterator[Row]:
    suspects: deque[Task] = deque()
    while queue or suspects:
        alone = bool(suspects)
        source = suspects if alone else queue
        pool = _pool(1 if alone else min(workers, len(queue)))
        running: dict[Future[Row], Task] = {}
        started: dict[Future[Row], float] = {}  # each run's start, for the hard wall limit
        finished_normally = False
        try:
            while source or running:
                while source and len(running) < (1 if alone else workers):
                    task = source.popleft()
                    future = pool.submit(work, task)
                    running[future], started[future] = task, time.monotonic()
                first_due_s = min(started.values()) + limits.wall_s + limits.grace_s
                finished, _ = wait(running, timeout=max(first_due_s - time.monotonic(), 0.0),
                                   return_when=FIRST_COMPLETED)
                stuck = [] if finished else _overdue(started, limits)
                if stuck:  # kill the pool (one worker cannot be killed alone) and start anew
                    _kill_workers(pool)
                    for future in stuck:
                        took_s = time.monotonic() - started.pop(future)
                        yield error_row(running.pop(future), RunLimitError(
                            "wall", limits, f"; its worker was killed {limits.grace_s:g} s past "
                            "it"), took_s)
                    source.extendleft(reversed(list(running.values())))
                    running.clear()
                    break
                broken = False
                for future in finished:
                    task = running.pop(future)
                    started.pop(future, None)
                    try:
                        yield future.result()
                    except BrokenProcessPool:
                        broken = True
                        if alone:
                            yield error_row(task, "WorkerDied: the run killed its worker process")
                        else:
                            suspects.append(task)
                if broken:
                    suspects.extend(running.values())
                    break
            finished_normally = True
        finally:
            if not finished_normally:  # stopped (SIGTERM, an error, the consumer closed us)
                _kill_workers(pool)
            pool.shutdown(wait=True, cancel_futures=True)


def run_dask(tasks: Sequence[Task], address: str,
             limits: RunLimits | None = None) -> Iterator[Row]:
    """Run on the Dask distributed scheduler at `address`, yielding rows in completion order.

    Its workers need `rex_bt` installed (the same version); world files travel with the tasks.
    A Dask worker runs tasks in threads, so only the tick limit holds there (see limits.py).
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
        futures = client.map(partial(run_task, limits=limits or RunLimits()), list(tasks),
                             pure=False)
        by_key = {f.key: t for f, t in zip(futures, tasks, strict=True)}
        try:
            for future in distributed.as_completed(futures):
                try:
                    yield future.result()
                except Exception as err:  # e.g. KilledWorker: one run lost, not the campaign
                    yield error_row(by_key[future.key], err)
        finally:
            client.cancel(futures)
    finally:
        client.close()


def run_tasks(tasks: Sequence[Task], *, workers: int, scheduler: str | None,
              limits: RunLimits | None = None) -> Iterator[Row]:
    """Rows of `tasks` in completion order: on Dask if a scheduler is given, else locally."""
    if scheduler:
        return run_dask(tasks, scheduler, limits)
    return run_local(tasks, workers, limits)
