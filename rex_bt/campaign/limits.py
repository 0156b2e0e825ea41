"""Per-run limits of a campaign (issue 22): simulated ticks, wall time and memory.

A run over a limit raises `RunLimitError` naming it; the campaign makes that an `error` row and
goes on. Inside the run's own process `enforced` holds two of them:

- memory: the address space may grow by at most `memory_mb` over what the process held when the
  run began (RLIMIT_AS), so an allocation past it raises MemoryError, which becomes this error;
- wall time: a SIGALRM after `wall_s` ends the run (main thread only); it raises a
  BaseException, which the runner's per-tick `except Exception` (a leaf's fault halts the run)
  lets through, and which becomes this error outside the run.

Ticks are RunConfig's `max_ticks`: a run that reaches it is over the limit. A run stuck in native
code never sees the alarm: the pool kills its worker `grace_s` later (execute.py).
The fuzzer (tests/fuzz_cases.py) runs what it accepts under these same limits.
"""

from __future__ import annotations

import contextlib
import math
import resource
import signal
import threading
import time
from collections.abc import Iterator
from dataclasses import dataclass, replace
from types import FrameType
from typing import TYPE_CHECKING, Any

from rex_bt.errors import RexError
from rex_bt.record.bounds import MAX_TICKS

if TYPE_CHECKING:
    from rex_bt.record.results import RunResult
    from rex_bt.run.config import RunConfig
    from rex_bt.world.scenario_types import Scenario

DEFAULT_RUN_TICKS = MAX_TICKS  # a run's own tick limit: the paper's run takes about 630
DEFAULT_RUN_WALL_S = 600.0  # the shipped worlds run in 0.3-3 s each
DEFAULT_RUN_MEMORY_MB = 2048.0  # the paper's run grows its process by about 45 MB
HARD_GRACE_S = 10.0  # past its wall limit by this much, a run's worker is killed
_MB = 1024 * 1024
# What each limit is called in a row and which option changes it
OPTION_OF_LIMIT = {"ticks": "--run-ticks", "wall": "--run-wall-s", "memory": "--run-memory-mb"}


@dataclass(frozen=True)
class RunLimits:
    """The most one run may take: simulated ticks, wall-clock seconds, address-space growth [MB].

    `grace_s`: how long past `wall_s` the pool waits for a run deaf to its alarm.
    """

    ticks: int = DEFAULT_RUN_TICKS
    wall_s: float = DEFAULT_RUN_WALL_S
    memory_mb: float = DEFAULT_RUN_MEMORY_MB
    grace_s: float = HARD_GRACE_S

    def __post_init__(self) -> None:
        if not (self.ticks >= 1 and math.isfinite(self.wall_s) and self.wall_s > 0
                and math.isfinite(self.memory_mb) and self.memory_mb > 0):
            raise RexError(f"run limits: expected ticks >= 1 and a finite wall time and memory "
                           f"above 0, found {self.ticks}, {self.wall_s:g} s, "
                           f"{self.memory_mb:g} MB")

    def describe(self, limit: str) -> str:
        """`the run limit of 600 s of wall time (--run-wall-s)`, and the like."""
        amount = {"ticks": f"{self.ticks} simulated ticks", "wall": f"{self.wall_s:g} s of wall "
                  "time", "memory": f"{self.memory_mb:g} MB of memory"}[limit]
        return f"the run limit of {amount} ({OPTION_OF_LIMIT[limit]})"


class _OverWallTime(BaseException):
    """Raised by the alarm inside a run: not an Exception, so no leaf or runner can catch it."""


class RunLimitError(RexError):
    """A run went over one of its limits: `limit` is ticks, wall or memory."""

    def __init__(self, limit: str, limits: RunLimits, detail: str = ""):
        self.limit = limit
        self.reason = f"over the {limit} limit"
        super().__init__(f"over {limits.describe(limit)}{detail}")


def _address_space_bytes() -> int:
    """The process's address space now (VmSize), from /proc; 0 where there is none."""
    try:
        with open("/proc/self/statm") as statm:
            return int(statm.read().split()[0]) * resource.getpagesize()
    except (OSError, ValueError, IndexError):
        return 0


@contextlib.contextmanager
def _memory_cap(limits: RunLimits) -> Iterator[None]:
    now = _address_space_bytes()
    soft, hard = resource.getrlimit(resource.RLIMIT_AS)
    cap = now + int(limits.memory_mb * _MB)
    if now == 0 or (hard != resource.RLIM_INFINITY and cap > hard):
        yield  # nothing to measure against, or a tighter cap already holds
        return
    resource.setrlimit(resource.RLIMIT_AS, (cap if soft == resource.RLIM_INFINITY
                                            else min(cap, soft), hard))
    try:
        yield
    except MemoryError:
        raise RunLimitError("memory", limits) from None
    finally:
        resource.setrlimit(resource.RLIMIT_AS, (soft, hard))


@contextlib.contextmanager
def _wall_cap(limits: RunLimits) -> Iterator[None]:
    """SIGALRM after wall_s; an outer timer (the fuzzer's own) is re-armed with what it had left."""
    def _over(_signum: int, _frame: FrameType | None) -> None:
        raise _OverWallTime

    outer_left_s, _ = signal.getitimer(signal.ITIMER_REAL)
    previous: Any = signal.signal(signal.SIGALRM, _over)
    start = time.monotonic()
    wall_s = min(limits.wall_s, outer_left_s) if outer_left_s > 0 else limits.wall_s
    signal.setitimer(signal.ITIMER_REAL, wall_s)
    try:
        yield
    except _OverWallTime:
        raise RunLimitError("wall", limits) from None
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
        if outer_left_s > 0:  # give the outer timer the rest of its time (at least a tick)
            signal.setitimer(signal.ITIMER_REAL,
                             max(outer_left_s - (time.monotonic() - start), 1e-3))


@contextlib.contextmanager
def enforced(limits: RunLimits) -> Iterator[None]:
    """Hold the wall-time and memory limits over the block, in the main thread of a process.

    Elsewhere (a Dask worker's thread) neither can be set for one run alone: only ticks hold.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    with _wall_cap(limits), _memory_cap(limits):
        yield


def limited_config(config: RunConfig, limits: RunLimits) -> RunConfig:
    """`config` with its tick limit no more than the run limit's."""
    return replace(config, max_ticks=min(config.max_ticks, limits.ticks))


def check_result(result: RunResult, limits: RunLimits) -> RunResult:
    """Return `result`, or raise RunLimitError if the run ended on its tick or memory limit.

    A MemoryError in a leaf is a fault the runner halts on (`fault in X: MemoryError: ...`):
    under the memory cap it is the cap that was reached.
    """
    if result.outcome == "halted" and result.stats.ticks >= limits.ticks:
        raise RunLimitError("ticks", limits)
    if result.outcome == "halted" and ": MemoryError" in result.reason:
        raise RunLimitError("memory", limits, f" ({result.reason[:120]})")
    return result


def run_limited(scenario: Scenario, config: RunConfig, limits: RunLimits) -> RunResult:
    """Run `scenario` under `limits`; RunLimitError names the limit a run goes over."""
    from rex_bt.run.runner import run_scenario

    with enforced(limits):
        result = run_scenario(scenario, limited_config(config, limits))
    return check_result(result, limits)
