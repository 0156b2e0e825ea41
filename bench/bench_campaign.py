"""Campaign throughput: runs/s on the local pool and on a two-worker Dask LocalCluster.

Both are timed as whole `rex campaign` processes (start-up, world generation, summary
included; plots skipped), then a cProfile of a few single runs shows where a run's time goes.

    python bench/bench_campaign.py [--worlds 200] [--strategies element,sequence,volume]
"""

from __future__ import annotations

import argparse
import cProfile
import io
import pstats
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def _campaign(out: Path, worlds: int, strategies: str, *extra: str) -> float:
    """Run one `rex campaign` subprocess; return its wall time [s]."""
    cmd = [sys.executable, "-m", "rex_bt.cli", "campaign", "--random", str(worlds), "--seed", "0",
           "--strategies", strategies, "--no-plots", "--out", str(out), *extra]
    start = time.perf_counter()
    done = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.perf_counter() - start
    if done.returncode not in (0, 1):  # 1: finished, some runs failed
        sys.exit(f"campaign failed ({done.returncode}): {done.stderr.strip()}")
    print("   ", next((line for line in done.stdout.splitlines() if " runs (" in line), ""))
    return wall


def _profile(worlds_dir: Path, runs: int, top: int) -> None:
    from rex_bt.campaign.plan import STRATEGIES
    from rex_bt.run.config import RunConfig
    from rex_bt.run.runner import run_world

    worlds = sorted(worlds_dir.glob("*.yaml"))[:runs]
    profiler = cProfile.Profile()
    start = time.perf_counter()
    profiler.enable()
    for i, world in enumerate(worlds):
        run_world(world, RunConfig(strategy=STRATEGIES[i % len(STRATEGIES)], seed=0))
    profiler.disable()
    wall = time.perf_counter() - start
    print(f"\ncProfile of {len(worlds)} single runs in one process ({wall:.2f} s, "
          f"{wall / max(len(worlds), 1):.3f} s/run), top {top} by cumulative time:")
    text = io.StringIO()
    pstats.Stats(profiler, stream=text).sort_stats("cumulative").print_stats(top)
    print("\n".join(line for line in text.getvalue().splitlines() if line.strip())[-4000:])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--worlds", type=int, default=200)
    parser.add_argument("--strategies", default="element,sequence,volume")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--profile-runs", type=int, default=6)
    parser.add_argument("--top", type=int, default=25)
    parser.add_argument("--repeats", type=int, default=1,
                        help="alternate pool and Dask this many times; keep each one's best")
    args = parser.parse_args()
    import distributed

    runs = args.worlds * len(args.strategies.split(","))
    with tempfile.TemporaryDirectory(prefix="bench_campaign_") as tmp:
        root = Path(tmp)
        print(f"{args.worlds} random worlds x {args.strategies} = {runs} runs")
        pool_s = dask_s = float("inf")
        for i in range(args.repeats):
            print(f"local pool, {args.workers} processes:")
            pool_s = min(pool_s, _campaign(root / f"pool{i}", args.worlds, args.strategies,
                                           "--workers", str(args.workers)))
            print(f"Dask LocalCluster, {args.workers} worker processes x 1 thread:")
            with distributed.LocalCluster(n_workers=args.workers, threads_per_worker=1,
                                          processes=True, host="127.0.0.1",
                                          dashboard_address=":0") as cluster:
                dask_s = min(dask_s, _campaign(root / f"dask{i}", args.worlds, args.strategies,
                                               "--scheduler", cluster.scheduler_address))
        print(f"\n{'':18}{'wall [s]':>10}{'runs/s':>10}")
        print(f"{'local pool':18}{pool_s:10.2f}{runs / pool_s:10.2f}")
        print(f"{'Dask LocalCluster':18}{dask_s:10.2f}{runs / dask_s:10.2f}")
        print(f"ratio Dask / pool (runs/s): {pool_s / dask_s:.3f}")
        _profile(root / "pool0" / "worlds", args.profile_runs, args.top)


if __name__ == "__main__":
    main()
