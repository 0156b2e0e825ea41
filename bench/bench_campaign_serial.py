"""What a campaign does in one place, per run: the serial costs that bound scaling to N machines.

    python bench/bench_campaign_serial.py [--tasks 400] [--worlds 100] [--no-dask]

The campaign process generates the worlds, hands out the tasks and stores each row; on Dask the
scheduler also handles every task. Runs themselves scale with the workers, these do not. Each is
timed here with runs that cost nothing (a world text that does not parse: an error row right
after the worker's imports), so what is left is the dispatch: wall per task with 2 workers, and
the CPU of this process (which holds the pool's feeder, or the Dask client and scheduler) per
task. A campaign of runs costing R s of CPU on C cores in all can reach at most
min(C / R, 1 / serial) runs/s.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path

from rex_bt.campaign.execute import Row, run_dask, run_local
from rex_bt.campaign.plan import Task, build_plan, generate_worlds, resolve_rulebooks
from rex_bt.campaign.store import RowStore


def _cpu_s() -> float:
    return time.process_time()  # this process, all its threads


def _dispatch(label: str, run: Callable[[Sequence[Task]], Iterator[Row]], n: int) -> None:
    tasks = [Task(f"/nowhere/w{i}.yaml", "volume", "paper1985", None, 0, "a: [", None)
             for i in range(n)]
    list(run(tasks[:4]))  # workers started and warm
    wall0, cpu0 = time.perf_counter(), _cpu_s()
    rows = list(run(tasks))
    wall, cpu = time.perf_counter() - wall0, _cpu_s() - cpu0
    assert all(r["outcome"] == "error" for r in rows) and len(rows) == n
    print(f"{label:34} {1000 * wall / n:7.2f} ms wall/task  {1000 * cpu / n:7.2f} ms CPU/task "
          f"here", flush=True)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tasks", type=int, default=400)
    parser.add_argument("--worlds", type=int, default=100)
    parser.add_argument("--no-dask", dest="dask", action="store_false")
    args = parser.parse_args()
    print(f"load average {os.getloadavg()[0]:.2f}")
    with tempfile.TemporaryDirectory(prefix="bench_serial_") as tmp:
        cpu0 = _cpu_s()
        worlds = generate_worlds(Path(tmp) / "worlds", args.worlds, 31, 2)
        tasks = build_plan(worlds, ("volume",), resolve_rulebooks(None), 31)
        gen = _cpu_s() - cpu0
        print(f"{'world generation + plan':34} {1000 * gen / args.worlds:7.2f} ms CPU/world")
        row: Row = {"world": "w.yaml", "strategy": "volume", "rulebook": "paper1985", "seed": 0,
                    "outcome": "exposed", "reason": "x" * 40, "wall_s": 0.25}
        rows = [{**row, "world": t.world} for t in tasks]
        store = RowStore(Path(tmp) / "out")
        cpu0 = _cpu_s()
        store.open([])
        for r in rows:
            store.append(r)
        store.close()
        store.rewrite(rows)
        print(f"{'rows stored (append, then rewrite)':34} "
              f"{1000 * (_cpu_s() - cpu0) / len(rows):7.2f} ms CPU/row")
    _dispatch("local pool, 2 workers", lambda t: run_local(t, 2), args.tasks)
    if args.dask:
        import distributed

        with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                      host="127.0.0.1", dashboard_address=":0") as cluster:
            _dispatch("Dask LocalCluster, 2 workers", lambda t: run_dask(
                t, cluster.scheduler_address), args.tasks)
    print(f"load average at the end {os.getloadavg()[0]:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
