"""Instructions a run or a plan costs, counted by callgrind: a figure a shared host cannot move.

    python bench/bench_instructions.py runs WORLDS [--rules paper1985] [--seed 31] [--count 8]
                                       [--strategy volume] [--before DIR]
    python bench/bench_instructions.py plans RECORDED.pkl [--count 1000] [--before DIR]
    python bench/bench_instructions.py commands [WORLD] [--before DIR]

On a 2-core VM whose host is shared, CPU seconds of the same code moved by 1.6x between
windows an hour apart (docs/SPEED.md, session 10), so a change of a few percent could not be
seen. This counts instructions instead (valgrind's callgrind, `Collected` Ir): with one BLAS
thread, a fixed hash seed and address randomisation off, the same tree gives the same count to
the instruction, run after run, at any load. `runs` counts `--count` runs of the folder's first
worlds after a warm one (as a campaign worker runs them); `plans` replays the plans
`bench/replay_plans.py record` kept. Each figure is the count of a process that does the work
less that of one that stops before it, so imports, loading and the warm run cancel. `--before`
counts an earlier tree (`git archive COMMIT | tar -x -C DIR`) the same way and prints the ratio.
`commands` counts issue 27's whole processes (`bench_run.py --cpu`'s): `rex run` of the paper
example in volume and in element, and the imports-only command, and prints their ratios.

What it cannot see: cycles. numpy's SIMD kernels under valgrind take its AVX2 paths (valgrind
has no AVX-512), and cache misses (a garbage collection's walk over the heap) cost nothing
here. So a change that moves this figure moves the work; whether it moves seconds as much is
for `bench_run.py --cpu` in a quiet window. About 50x slower than a plain run.
"""

from __future__ import annotations

import argparse
import os
import pickle
import platform
import re
import shutil
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
COLLECTED = re.compile(r"Collected\s*:\s*(\d+)")
# One BLAS thread (a spinning pool thread counts a varying number of instructions) and one
# string hash: with these and no address randomisation the count repeats exactly.
QUIET_ENV = {"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1",
             "PYTHONHASHSEED": "0"}


def _work_runs(worlds: Path, rules: str, seed: int, strategy: str, count: int) -> None:
    """One warm run, then `count` runs of the next worlds (the measured work when count > 0)."""
    from rex_bt.run.config import RunConfig
    from rex_bt.run.runner import run_scenario
    from rex_bt.world.scenario import load_scenario

    paths = sorted(worlds.glob("*.yaml"))
    if len(paths) < count + 1:
        sys.exit(f"{worlds}: {count + 1} worlds wanted (one warm), {len(paths)} found")
    config = RunConfig(strategy=strategy, rules=rules, seed=seed)
    for path in paths[: count + 1]:
        run_scenario(load_scenario(path), config)


def _work_plans(recorded: Path, count: int, warm: int = 20) -> None:
    """Plan the first `warm` recorded calls, then the next `count` (the measured work)."""
    from robot.model import RexArm
    from robot.motion import plan_motion

    calls = pickle.loads(recorded.read_bytes())
    if len(calls) < warm + count:
        sys.exit(f"{recorded}: {warm + count} plans wanted ({warm} warm), {len(calls)} kept")
    arms: dict[object, RexArm] = {}
    for placement, *_ in calls:
        arms.setdefault(placement, RexArm.load(placement))
    for placement, args, kwargs, _ in calls[: warm + count]:
        plan_motion(arms[placement], *args, **kwargs)


def _count(tree: Path, work: list[str]) -> int:
    """Instructions of one child process doing `work` with `tree` first on the path.

    `work` is this script's child arguments, or a whole command after "--".
    """
    child = work[1:] if work[:1] == ["--"] else [sys.executable, __file__, "--child", *work]
    argv = ["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null", *child]
    if shutil.which("setarch"):  # no address randomisation: the same heap, the same count
        argv = ["setarch", platform.machine(), "-R", *argv]
    env = {**os.environ, **QUIET_ENV, "PYTHONPATH": str(tree)}
    out = subprocess.run(argv, env=env, cwd=tree, capture_output=True, text=True)
    found = COLLECTED.search(out.stderr)
    if out.returncode != 0 or found is None:
        sys.exit(f"valgrind in {tree} failed ({out.returncode}):\n{out.stderr[-2000:]}")
    return int(found.group(1))


def per_unit(trees: list[Path], work: list[str], count: int, jobs: int) -> list[float]:
    """Instructions per run or plan: the process with the work less the one stopping before it.

    Args:
        trees: the source trees to count (each first on the path in its processes).
        work: the child's arguments, without the count.
        count: how many runs or plans are measured.
        jobs: how many valgrind processes at once (the counts do not depend on it).

    Returns:
        Per tree, instructions per unit of work.
    """
    asks = [(tree, [*work, str(n)]) for tree in trees for n in (count, 0)]
    with ThreadPoolExecutor(max_workers=jobs) as pool:
        got = list(pool.map(lambda ask: _count(*ask), asks))
    return [(got[2 * i] - got[2 * i + 1]) / count for i in range(len(trees))]


IMPORTS_ONLY = "import rex_bt.cli, pinocchio, coal, ruckig, py_trees, numpy, yaml"  # bench_run's


def command_ratios(trees: list[tuple[str, Path]], world: Path, jobs: int) -> None:
    """Print issue 27's two process ratios, in instructions, for each tree."""
    py = sys.executable
    commands = {
        "imports only": [py, "-c", IMPORTS_ONLY],
        "run volume": [py, "-m", "rex_bt.cli", "run", str(world), "--json"],
        "run element": [py, "-m", "rex_bt.cli", "run", str(world), "--strategy", "element",
                        "--json"],
    }
    asks = [(tree, ["--", *argv]) for _, tree in trees for argv in commands.values()]
    with ThreadPoolExecutor(max_workers=jobs) as pool:
        got = iter(list(pool.map(lambda ask: _count(*ask), asks)))
    for name, _ in trees:
        n = {label: next(got) for label in commands}
        print(f"{name:6} " + ", ".join(f"{k} {v / 1e6:.0f} M" for k, v in n.items())
              + f"; run volume / imports only {n['run volume'] / n['imports only']:.2f}x"
              + f", element / volume {n['run element'] / n['run volume']:.2f}x")


def main() -> int:
    if len(sys.argv) > 1 and sys.argv[1] == "--child":
        mode, *rest = sys.argv[2:]
        if mode == "runs":
            _work_runs(Path(rest[0]), rest[1], int(rest[2]), rest[3], int(rest[4]))
        else:
            _work_plans(Path(rest[0]), int(rest[1]))
        return 0
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="mode", required=True)
    runs = sub.add_parser("runs", help="whole runs of a folder's worlds")
    runs.add_argument("worlds", type=Path)
    runs.add_argument("--rules", default="paper1985")
    runs.add_argument("--seed", type=int, default=0)
    runs.add_argument("--strategy", default="volume")
    runs.add_argument("--count", type=int, default=8)
    plans = sub.add_parser("plans", help="plans kept by bench/replay_plans.py record")
    plans.add_argument("recorded", type=Path)
    plans.add_argument("--count", type=int, default=1000)
    cmds = sub.add_parser("commands", help="issue 27's whole processes and their ratios")
    cmds.add_argument("world", type=Path, nargs="?", default=ROOT / "worlds/paper_example.yaml")
    for p in (runs, plans, cmds):
        p.add_argument("--before", type=Path, metavar="DIR")
        p.add_argument("--jobs", type=int, default=2, help="valgrind processes at once")
    args = parser.parse_args()
    if shutil.which("valgrind") is None:
        sys.exit("valgrind is not installed (Debian: apt install valgrind)")
    trees = [("now", ROOT)] + ([("before", args.before.resolve())] if args.before else [])
    if args.mode == "commands":
        command_ratios(trees, args.world.resolve(), args.jobs)
        return 0
    if args.mode == "runs":
        work = ["runs", str(args.worlds.resolve()), args.rules, str(args.seed), args.strategy]
        unit = "run"
    else:
        work, unit = ["plans", str(args.recorded.resolve())], "plan"
    found = per_unit([tree for _, tree in trees], work, args.count, args.jobs)
    counts = {name: n for (name, _), n in zip(trees, found, strict=True)}
    for name, n in counts.items():
        print(f"{name:6} {n / 1e6:10.2f} M instructions a {unit} ({args.count} {unit}s)")
    if args.before:
        print(f"now / before {counts['now'] / counts['before']:.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
