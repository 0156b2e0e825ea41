"""Whole-process timing of `rex run` on the paper's example, per strategy.

Run by hand: `python bench/bench_run.py [--repeat N] [WORLD]`. Each run is a fresh process
(`python -m rex_bt.cli run --json`), timed by wall clock, with its own peak memory from
`os.wait4`. The baseline measured in the same session is the bare start-up: a process that
imports the same stack and exits; every run is also printed as a multiple of it.
Targets on a 2-core machine: volume < 2 s, element < 5 s, peak memory < 500 MB.

`--cpu` prints issue 15's ratios instead: CPU time (user + sys, from wait4 of each child) and
peak RSS of whole processes, median of N, each command alternated with the issue's imports-only
command, so a loaded machine's wall clock does not enter the ratio. `--before DIR` runs an
earlier source tree alternated with this one, for a before/after ratio from the same session.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
TARGETS_S = {"element": 5.0, "sequence": 5.0, "volume": 2.0}
STARTUP = "import rex_bt.cli, rex_bt.run.runner, pinocchio, coal, ruckig, py_trees"


def timed(argv: list[str]) -> tuple[float, float, bytes]:
    """Wall time [s], peak RSS [MB] and stdout of one child process."""
    t0 = time.perf_counter()
    proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, cwd=ROOT)
    assert proc.stdout is not None
    out = proc.stdout.read()
    _, _, usage = os.wait4(proc.pid, 0)
    proc.returncode = 0
    wall = time.perf_counter() - t0
    return wall, usage.ru_maxrss / 1024.0, out  # ru_maxrss is in KiB on Linux


ISSUE_BASELINE = "import rex_bt.cli, pinocchio, coal, ruckig, py_trees, numpy, yaml"


def cpu_s(argv: list[str], root: Path = ROOT) -> tuple[float, float]:
    """CPU time [s] (user + sys) and peak RSS [MB] of one child process run to the end."""
    env = {**os.environ, "PYTHONPATH": str(root)}
    proc = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=root,
                            env=env)
    _, status, usage = os.wait4(proc.pid, 0)
    proc.returncode = 0
    if status != 0:
        sys.exit(f"{' '.join(argv)} failed in {root} (wait status {status})")
    return usage.ru_utime + usage.ru_stime, usage.ru_maxrss / 1024.0


def cpu_ratios(world: str, repeat: int, before: Path | None, only: str | None = None) -> int:
    """Print each command's median CPU time and its ratio to the imports-only command.

    With `before` (a source tree of earlier code), each command also runs from there, alternated
    with this tree's, and the after/before ratio of the medians is printed.
    """
    py = sys.executable
    commands = {
        "run volume": [py, "-m", "rex_bt.cli", "run", world, "--json"],
        "run element": [py, "-m", "rex_bt.cli", "run", world, "--strategy", "element", "--json"],
        "reach --json": [py, "-m", "rex_bt.cli", "reach", world, "--json"],
    }
    if only:
        commands = {k: v for k, v in commands.items() if k.split()[-1].lstrip("-") in only}
    print(f"CPU time (user+sys) of whole processes, median of {repeat}, alternated with "
          f"`python -c \"{ISSUE_BASELINE}\"`; load average {os.getloadavg()[0]:.1f}")
    roots = [ROOT] if before is None else [before, ROOT]
    for name, argv in commands.items():
        base: list[float] = []
        cost: dict[Path, list[float]] = {r: [] for r in roots}
        peak: dict[Path, float] = dict.fromkeys(roots, 0.0)
        for _ in range(repeat):
            base.append(cpu_s([py, "-c", ISSUE_BASELINE])[0])
            for root in roots:
                cpu, rss = cpu_s(argv, root)
                cost[root].append(cpu)
                peak[root] = max(peak[root], rss)
        b = statistics.median(base)
        for root in roots:
            c = statistics.median(cost[root])
            label = "before" if root != ROOT else "now"
            print(f"{name:13} {label:6} {c:6.2f} s CPU  baseline {b:5.2f} s  ratio {c / b:5.1f}x"
                  f"  peak {peak[root]:4.0f} MB", flush=True)
        if before is not None:
            ratio = statistics.median(cost[ROOT]) / statistics.median(cost[before])
            print(f"{name:13} now/before {ratio:.2f}")
    print(f"load average at the end {os.getloadavg()[0]:.1f}")
    return 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("world", nargs="?", default="worlds/paper_example.yaml")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--cpu", action="store_true", help="issue 15's CPU-time ratios")
    parser.add_argument("--only", metavar="LIST", help="with --cpu: some of volume,element,json "
                        "(json = reach --json)")
    parser.add_argument("--before", type=Path, metavar="DIR",
                        help="with --cpu: also run an earlier source tree, e.g. from "
                        "`git archive COMMIT | tar -x -C DIR`")
    args = parser.parse_args()
    if args.cpu:
        return cpu_ratios(args.world, args.repeat, args.before, args.only)
    py = sys.executable
    base = [timed([py, "-c", STARTUP])[0] for _ in range(args.repeat)]
    base_s = min(base)
    print(f"world {args.world}; {args.repeat} runs each; {os.cpu_count()} cores")
    print(f"baseline start-up (imports only): {base_s:.2f} s")
    print(f"{'strategy':9} {'wall min':>9} {'median':>7} {'x start-up':>10} {'peak MB':>8} "
          f"{'sim time':>9} {'sim/wall':>9} {'target':>7}")
    for strategy in ("element", "sequence", "volume"):
        walls, peaks = [], []
        sim_s = 0.0
        for _ in range(args.repeat):
            wall, peak, out = timed([py, "-m", "rex_bt.cli", "run", args.world,
                                     "--strategy", strategy, "--json"])
            walls.append(wall)
            peaks.append(peak)
            sim_s = float(json.loads(out)["stats"]["sim_time_s"])
        best = min(walls)
        ok = "ok" if best < TARGETS_S[strategy] else "MISSED"
        print(f"{strategy:9} {best:8.2f}s {statistics.median(walls):6.2f}s "
              f"{best / base_s:9.1f}x {max(peaks):8.0f} {sim_s:8.0f}s {sim_s / best:8.0f}x "
              f"{ok:>7}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
