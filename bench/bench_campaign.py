"""Campaign throughput: the issue's command on the local pool and on a two-worker Dask LocalCluster.

    python bench/bench_campaign.py [--random 100] [--seed 31] [--strategies volume]
                                   [--ground ideal] [--rules FILE]
                                   [--workers 2] [--repeats 1] [--before DIR] [--no-dask]

Issue 27's realistic campaign: `--random 40 --seed 21 --ground realistic --rules keyhole`.

Each campaign is a whole `rex campaign ... --no-plots` process (start-up, world generation,
rows and summary included), timed by wall clock and by the CPU time (user + sys) of every
process it used: the campaign, its forkserver and workers (this script is their subreaper, so it
collects them), or the Dask workers and the scheduler (in this process). Per core is the issue's
figure: runs / wall / workers. Modes alternate within each repeat, so that they share the load;
`--before DIR` (e.g. `git archive COMMIT | tar -x -C DIR`) adds an earlier tree's pool, whose
rows must equal this tree's. The Dask cluster is started and warmed (a run's modules imported)
before it is timed, as a standing cluster would be.
"""

from __future__ import annotations

import argparse
import contextlib
import ctypes
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import psutil  # type: ignore[import-untyped]

ROOT = Path(__file__).resolve().parent.parent
PR_SET_CHILD_SUBREAPER = 36


@dataclass(frozen=True)
class Timing:
    """One campaign process: its wall clock and the CPU of every process it used [s]."""

    runs: int
    wall_s: float
    cpu_s: float
    rows: list[dict[str, Any]]


def _children_cpu_s() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def _self_cpu_s() -> float:
    usage = resource.getrusage(resource.RUSAGE_SELF)
    return usage.ru_utime + usage.ru_stime


def _reap_orphans(known: set[int]) -> None:
    """Wait for the processes left to this subreaper (a pool campaign's forkserver).

    Children this process had before (Dask's resource tracker) are not waited for.
    """
    while orphans := [p.pid for p in psutil.Process().children() if p.pid not in known]:
        for pid in orphans:
            with contextlib.suppress(ChildProcessError):
                os.waitpid(pid, 0)


def _live_cpu_s(pids: list[int]) -> float:
    total = 0.0
    for pid in pids:
        times = psutil.Process(pid).cpu_times()
        total += times.user + times.system
    return total


def _campaign(tree: Path, out: Path, args: argparse.Namespace, *extra: str) -> Timing:
    """Run one `rex campaign` from source tree `tree`; wall and CPU of its own processes."""
    cmd = [sys.executable, "-m", "rex_bt.cli", "campaign", "--random", str(args.random),
           "--seed", str(args.seed), "--strategies", args.strategies, "--no-plots",
           "--ground", args.ground, *(("--rules", args.rules) if args.rules else ()),
           "--out", str(out), *extra]
    known = {p.pid for p in psutil.Process().children()}
    cpu0, start = _children_cpu_s(), time.perf_counter()
    done = subprocess.run(cmd, capture_output=True, text=True, cwd=tree,
                          env={**os.environ, "PYTHONPATH": str(tree)})
    wall = time.perf_counter() - start
    if "--scheduler" not in extra:
        _reap_orphans(known)  # the forkserver, and through it the workers' CPU
    if done.returncode not in (0, 1):  # 1: finished, some runs failed
        sys.exit(f"campaign failed ({done.returncode}): {done.stderr.strip()[-2000:]}")
    rows = [json.loads(line) for line in (out / "runs.jsonl").read_text().splitlines()]
    return Timing(len(rows), wall, _children_cpu_s() - cpu0, rows)


def _dask_campaign(out: Path, args: argparse.Namespace) -> Timing:
    """The same campaign through a fresh two-worker LocalCluster, warmed before the clock."""
    import distributed
    with distributed.LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True,
                                  host="127.0.0.1", dashboard_address=":0") as cluster, \
            distributed.Client(cluster) as client:
        client.run(lambda: bool(__import__("rex_bt.campaign.preload")))
        pids = [p.pid for p in psutil.Process().children(recursive=True)]
        live0, self0 = _live_cpu_s(pids), _self_cpu_s()
        timing = _campaign(ROOT, out, args, "--scheduler", cluster.scheduler_address)
        extra = _live_cpu_s(pids) - live0 + _self_cpu_s() - self0  # workers and scheduler
    return Timing(timing.runs, timing.wall_s, timing.cpu_s + extra, timing.rows)


def _line(label: str, t: Timing, workers: int) -> str:
    return (f"{label:22}{t.wall_s:9.2f}{t.cpu_s:9.2f}{t.runs / t.wall_s / workers:12.3f}"
            f"{t.runs / t.cpu_s:12.3f}")


def _without_wall(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    return [{k: v for k, v in r.items() if k != "wall_s"} for r in rows]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--random", type=int, default=100)
    parser.add_argument("--seed", type=int, default=31)
    parser.add_argument("--strategies", default="volume")
    parser.add_argument("--ground", default="ideal", help="ideal or realistic (issue 27)")
    parser.add_argument("--rules", default=None, help="a rulebook, e.g. keyhole (issue 27)")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--repeats", type=int, default=1)
    parser.add_argument("--before", type=Path, metavar="DIR")
    parser.add_argument("--no-dask", dest="dask", action="store_false")
    args = parser.parse_args()
    libc = ctypes.CDLL(None, use_errno=True)
    if libc.prctl(PR_SET_CHILD_SUBREAPER, 1, 0, 0, 0) != 0:
        sys.exit(f"prctl(PR_SET_CHILD_SUBREAPER): errno {ctypes.get_errno()}")
    rules = f" --rules {args.rules}" if args.rules else ""
    print(f"rex campaign --random {args.random} --seed {args.seed} --strategies "
          f"{args.strategies} --ground {args.ground}{rules} --workers {args.workers} --no-plots; "
          f"load average {os.getloadavg()[0]:.2f}")
    print(f"{'':22}{'wall [s]':>9}{'CPU [s]':>9}{'runs/s/core':>12}{'runs/CPU s':>12}")
    best: dict[str, Timing] = {}
    with tempfile.TemporaryDirectory(prefix="bench_campaign_") as tmp:
        for i in range(args.repeats):
            modes: list[tuple[str, Any]] = [("local pool", lambda o: _campaign(
                ROOT, o, args, "--workers", str(args.workers)))]
            if args.before is not None:
                modes.append(("local pool, before", lambda o: _campaign(
                    args.before.resolve(), o, args, "--workers", str(args.workers))))
            if args.dask:
                modes.append(("Dask LocalCluster", lambda o: _dask_campaign(o, args)))
            for label, run in modes:
                t = run(Path(tmp) / f"{label.replace(' ', '_').replace(',', '')}{i}")
                print(_line(label, t, args.workers), flush=True)
                if label not in best or t.wall_s < best[label].wall_s:
                    best[label] = t
    pool = best["local pool"]
    print(f"best of {args.repeats}; load average at the end {os.getloadavg()[0]:.2f}")
    for label, t in best.items():
        if label == "local pool":
            continue
        same = _without_wall(t.rows) == _without_wall(pool.rows)
        print(f"{label} / local pool: wall {t.wall_s / pool.wall_s:.3f}, CPU "
              f"{t.cpu_s / pool.cpu_s:.3f}, runs/s {pool.wall_s / t.wall_s:.3f}; rows "
              f"{'identical' if same else 'DIFFER'} (but wall_s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
