"""Campaign throughput per core from CPU time: runs / CPU second, this tree against an earlier one.

Run by hand: `python bench/bench_campaign_cpu.py [--random 10] [--seed 31] [--before DIR]`.
Each tree runs the campaign's own worker function (`run_task`) over the same random worlds in
one fresh process (no pool: bench_campaign.py times whole campaigns) and reports its CPU time
(user + sys), peak RSS and rows, and per run: run_scenario (and the arm load inside it), the
rest of the worker function (world text parse and checks, rulebook, row), and the campaign
process's share (world generation and plan, the store and the summary). `--before DIR` (e.g.
`git archive COMMIT | tar -x -C DIR`) runs an earlier tree right after; the rows must agree.
A pool of K workers reaches about K times the per-core figure when the machine has K free cores.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
CHILD = """
import json, os, resource, sys, time
from pathlib import Path
from rex_bt.campaign.plan import build_plan, generate_worlds, resolve_rulebooks
from rex_bt.campaign.execute import run_task
from rex_bt.campaign.store import RowStore
from rex_bt.campaign.summary import summarize
import rex_bt.run.runner as runner
import robot.model as model
spent = {"run_scenario": 0.0, "arm_load": 0.0}
def timed(fn, key):
    def call(*args, **kwargs):
        cpu0 = time.process_time()
        try:
            return fn(*args, **kwargs)
        finally:
            spent[key] += time.process_time() - cpu0
    return call
runner.run_scenario = timed(runner.run_scenario, "run_scenario")  # run_task imports it per call
model.RexArm.load = classmethod(timed(model.RexArm.load.__func__, "arm_load"))
cpu0 = time.process_time()
worlds = generate_worlds(Path(sys.argv[1]), int(sys.argv[2]), int(sys.argv[3]), 2)
tasks = build_plan(worlds, ("volume",), resolve_rulebooks(None), int(sys.argv[3]))
plan = time.process_time() - cpu0
cpu0 = time.process_time()
rows = [run_task(t) for t in tasks]
cpu = time.process_time() - cpu0
cpu0 = time.process_time()
store = RowStore(Path(sys.argv[1]) / "out")
store.open([])
for r in rows:
    store.append(r)
store.close()
store.rewrite(rows)
summarize(rows)
stored = time.process_time() - cpu0
for r in rows:
    r.pop("wall_s")
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
print(json.dumps({"runs": len(rows), "cpu_s": cpu, "peak_mb": peak, "rows": rows,
                  "plan_s": plan, "store_s": stored, **spent}))
"""


def measure(root: Path, count: int, seed: int) -> dict[str, Any]:
    """Run `count` random worlds in one process from source tree `root`."""
    with tempfile.TemporaryDirectory() as tmp:
        done = subprocess.run([sys.executable, "-c", CHILD, tmp, str(count), str(seed)],
                              cwd=root, env={**os.environ, "PYTHONPATH": str(root)},
                              capture_output=True, text=True, check=True)
    result: dict[str, Any] = json.loads(done.stdout)
    return result


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--random", type=int, default=10)
    parser.add_argument("--seed", type=int, default=31)
    parser.add_argument("--before", type=Path, metavar="DIR")
    args = parser.parse_args()
    print(f"{args.random} random worlds from seed {args.seed}, volume, one process each; "
          f"load average {os.getloadavg()[0]:.1f}")
    results: dict[str, dict[str, Any]] = {}
    for label, root in (("now", ROOT), ("before", args.before)):
        if root is None:
            continue
        r = results[label] = measure(root, args.random, args.seed)
        runs, cpu = float(r["runs"]), float(r["cpu_s"])
        print(f"{label:6} {runs:.0f} runs in {cpu:7.1f} s CPU: {runs / cpu:5.2f} runs/s per core, "
              f"peak {float(r['peak_mb']):.0f} MB", flush=True)
        ms = {k: 1000 * float(r[k]) / runs for k in ("run_scenario", "arm_load", "plan_s",
                                                      "store_s")}
        print(f"       per run [ms CPU]: run_scenario {ms['run_scenario']:.1f} (of which "
              f"RexArm.load {ms['arm_load']:.2f}); the rest of run_task "
              f"{1000 * cpu / runs - ms['run_scenario']:.1f}; world generation + plan "
              f"{ms['plan_s']:.2f}; rows stored + summary {ms['store_s']:.2f}")
    if "before" in results:
        now, before = results["now"], results["before"]
        same = now["rows"] == before["rows"]
        print(f"now/before CPU {now['cpu_s'] / before['cpu_s']:.2f}; "
              f"rows {'identical' if same else 'DIFFER'}")
    print(f"load average at the end {os.getloadavg()[0]:.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
