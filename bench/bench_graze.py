"""CPU time of keyhole runs against earlier code, whose output must be the same byte for byte.

Run by hand: `python bench/bench_graze.py [WORLD ...] [--before REV ...] [--repeat N]`.
Each REV (default `main`) is exported with `git archive` to a temporary folder; every world then
runs as `python -m rex_bt.cli run WORLD --rules keyhole --json` from each tree in turn (fresh
processes, alternated, so a loaded machine's drift enters every tree alike). It prints the median
CPU time (user + sys, from wait4) of each, the ratio of this tree's to each REV's, and whether the
JSON documents are identical: a speed-up of the graze search (`robot.graze`, issue 24) must not
change a single byte. Default world: worlds/plastic_unseen_by_radar.yaml, which benches.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
DEFAULT_WORLD = "worlds/plastic_unseen_by_radar.yaml"


def export(rev: str, into: Path) -> Path:
    """The source tree of `rev` (a commit or branch), unpacked into `into`."""
    into.mkdir(parents=True)
    archive = subprocess.run(["git", "-C", str(ROOT), "archive", rev], check=True,
                             capture_output=True).stdout
    subprocess.run(["tar", "-x", "-C", str(into)], input=archive, check=True)
    return into


def cpu_run(root: Path, world: str, rules: str) -> tuple[float, bytes]:
    """CPU time [s] (user + sys) and stdout of one `rex run --json` from the tree `root`."""
    argv = [sys.executable, "-m", "rex_bt.cli", "run", world, "--rules", rules, "--json"]
    env = {**os.environ, "PYTHONPATH": str(root)}  # ahead of the venv's editable install
    proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, cwd=root,
                            env=env)
    assert proc.stdout is not None
    out = proc.stdout.read()
    _, status, usage = os.wait4(proc.pid, 0)
    proc.returncode = 0
    if status != 0:
        sys.exit(f"{' '.join(argv)} failed in {root} (wait status {status})")
    return usage.ru_utime + usage.ru_stime, out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("worlds", nargs="*", default=[DEFAULT_WORLD])
    parser.add_argument("--before", nargs="+", default=["main"], metavar="REV")
    parser.add_argument("--rules", default="keyhole")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="bench_graze_") as tmp:
        trees = {rev: export(rev, Path(tmp) / f"tree{k}") for k, rev in enumerate(args.before)}
        trees["this tree"] = ROOT
        print(f"CPU time (user+sys), median of {args.repeat}, `rex run WORLD --rules "
              f"{args.rules} --json`; load average {os.getloadavg()[0]:.1f}")
        for world in args.worlds:
            cpu: dict[str, list[float]] = {name: [] for name in trees}
            outs: dict[str, bytes] = {}
            for _ in range(args.repeat):
                for name, root in trees.items():
                    seconds, outs[name] = cpu_run(root, world, args.rules)
                    cpu[name].append(seconds)
            now = statistics.median(cpu["this tree"])
            for name in trees:
                median = statistics.median(cpu[name])
                same = "same JSON" if outs[name] == outs["this tree"] else "JSON DIFFERS"
                print(f"{world}  {name:10} {median:6.2f} s CPU  this/it {now / median:5.2f}"
                      f"  {same}", flush=True)
    print(f"load average at the end {os.getloadavg()[0]:.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
