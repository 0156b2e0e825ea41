"""Whole-process timing of `rex reach WORLD --json`, this tree against an earlier one.

Run by hand: `python bench/bench_reach.py [--repeat N] [--before DIR] [WORLD ...]`. Each run is a
fresh process (`python -m rex_bt.cli reach WORLD --json`), its CPU time (user + sys) and peak RSS
from `os.wait4`, its wall clock beside. With `--before DIR` (a source tree of earlier code, e.g.
/tmp/speed_before) the two trees run alternated, so load drifts hit both alike, and the line
gives the after/before ratio of the medians and how many of the JSON's shares differ.
Issue 15's target: the paper site in <= 3 s.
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
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
TARGET_S = 3.0


def run_reach(root: Path, world: str) -> tuple[float, float, float, dict[str, Any]]:
    """CPU [s], wall [s], peak RSS [MB] and the parsed JSON of one `rex reach` from `root`."""
    env = {**os.environ, "PYTHONPATH": str(root)}
    argv = [sys.executable, "-m", "rex_bt.cli", "reach", str(Path(world).resolve()), "--json"]
    t0 = time.perf_counter()
    proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, cwd=root,
                            env=env)
    assert proc.stdout is not None
    out = proc.stdout.read()
    _, status, usage = os.wait4(proc.pid, 0)
    proc.returncode = 0
    wall = time.perf_counter() - t0
    if status != 0:
        sys.exit(f"{' '.join(argv)} failed in {root} (wait status {status})")
    return usage.ru_utime + usage.ru_stime, wall, usage.ru_maxrss / 1024.0, json.loads(out)


def shares(table: dict[str, Any]) -> dict[tuple[str, str], float]:
    """(tool, heading) -> share of one `rex reach --json` output."""
    return {(r["tool"], r["heading"]): r["share"] for r in table["reach"]}


def main() -> int:
    """Print median CPU and wall per world, and the after/before ratio when asked."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("worlds", nargs="*", default=[str(ROOT / "worlds/paper_example.yaml")])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--before", type=Path, help="an earlier source tree, run alternated")
    args = parser.parse_args()
    roots = [ROOT] if args.before is None else [args.before.resolve(), ROOT]
    print(f"`rex reach WORLD --json`, whole processes, median of {args.repeat}"
          f"{', alternated with ' + str(roots[0]) if args.before else ''}; "
          f"load average {os.getloadavg()[0]:.1f}")
    for world in args.worlds:
        cpu: dict[Path, list[float]] = {r: [] for r in roots}
        wall: dict[Path, list[float]] = {r: [] for r in roots}
        peak: dict[Path, float] = dict.fromkeys(roots, 0.0)
        outputs: dict[Path, dict[str, Any]] = {}
        for _ in range(args.repeat):
            for root in roots:
                c, w, rss, out = run_reach(root, world)
                cpu[root].append(c)
                wall[root].append(w)
                peak[root] = max(peak[root], rss)
                outputs[root] = out
        name = Path(world).stem
        for root in roots:
            label = "after " if root == ROOT else "before"
            print(f"  {name:<22} {label} cpu {statistics.median(cpu[root]):6.2f} s  wall "
                  f"{statistics.median(wall[root]):6.2f} s  peak {peak[root]:5.0f} MB")
        after = statistics.median(cpu[ROOT])
        verdict = "ok" if after <= TARGET_S else "over"
        line = f"  {name:<22} after cpu {after:.2f} s vs target {TARGET_S:g} s: {verdict}"
        if args.before:
            old, new = shares(outputs[roots[0]]), shares(outputs[ROOT])
            differ = [f"{t} {h} {old[t, h]:.4f}->{new[t, h]:.4f}" for t, h in old
                      if old[t, h] != new.get((t, h))]
            line += (f"; after/before cpu {after / statistics.median(cpu[roots[0]]):.2f}x; "
                     f"{len(differ)} of {len(old)} shares differ"
                     f"{': ' + ', '.join(differ) if differ else ''}")
        print(line)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
