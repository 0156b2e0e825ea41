"""Where a campaign's runs spend their time, by function: a pyinstrument profile of many worlds.

    python bench/profile_worlds.py WORLDS [--rules keyhole] [--seed 21] [--count 20]
                                   [--strategy volume] [--before DIR]

Runs `run_scenario` on the first `--count` worlds of the folder in one process (after one warm
run, as a campaign worker does), sampled by pyinstrument, and prints each function's inclusive
share and milliseconds per run (outermost calls only, so nested lines overlap). With `--before
DIR` (a tree, e.g. `git archive COMMIT | tar -x -C DIR`, byte-compiled), the same profile of
that tree runs in a child process and the two are printed side by side. Shares compare across
a loaded machine's runs better than seconds do.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
# (label, function name, file suffix)
FUNCTIONS = (
    ("run_scenario", "run_scenario", "rex_bt/run/runner.py"),
    ("Machine.prepare", "prepare", "rex_bt/machine.py"),
    ("plan_motion", "plan_motion", "robot/motion.py"),
    ("  straight legs (straight_ahead)", "straight_ahead", "robot/motion_legs.py"),
    ("  one target alone (_way_alone)", "_way_alone", "robot/motion.py"),
    ("  the blend (_blend)", "_blend", "robot/motion.py"),
    ("  IK (ToolIk.solve)", "solve", "robot/ik.py"),
    ("  clearance (check_path)", "check_path", "robot/clearance.py"),
    ("  leg samples (leg_samples)", "leg_samples", "robot/leg_sampling.py"),
    ("  checker set-up (soil)", "__init__", "robot/clearance.py"),
    ("  timing (plan_segments)", "plan_segments", "robot/trajectory.py"),
    ("recorded motions (timed_motion)", "timed_motion", "rex_bt/machine.py"),
    ("local planner (dig_passes)", "dig_passes", "robot/tools/digging.py"),
    ("ground advance", "advance", "rex_bt/sim/site.py"),
    ("world model (integrate)", "integrate", "rex_bt/world_model/model.py"),
    ("strike risk (command_rate)", "command_rate", "rex_bt/knowledge/risk.py"),
    ("evaluate (Evaluate.update)", "update", "rex_bt/behaviours/evaluate.py"),
    ("tree watch (after_tick)", "after_tick", "rex_bt/run/runner.py"),
)


def profile(worlds: Path, rules: str, seed: int, count: int, strategy: str) -> dict[str, Any]:
    """Profile the runs in this process; per label its seconds, and the run count and CPU."""
    from profile_run import _inclusive  # bench/ is on the path when run as a script
    from pyinstrument import Profiler

    from rex_bt.run.config import RunConfig
    from rex_bt.run.runner import run_scenario
    from rex_bt.world.scenario import load_scenario

    paths = sorted(worlds.glob("*.yaml"))[:count]
    config = RunConfig(strategy=strategy, rules=rules, seed=seed)
    run_scenario(load_scenario(paths[0]), config)  # warm: a worker's first run builds caches
    profiler = Profiler(interval=0.0005)
    cpu0 = time.process_time()
    profiler.start()
    for path in paths:
        run_scenario(load_scenario(path), config)
    profiler.stop()
    cpu_s = time.process_time() - cpu0
    root = profiler.last_session.root_frame() if profiler.last_session else None
    assert root is not None
    seconds = {label: _inclusive(root, name, suffix) for label, name, suffix in FUNCTIONS}
    return {"runs": len(paths), "cpu_s": cpu_s, "total_s": float(root.time), "seconds": seconds}


def _child(tree: Path, args: argparse.Namespace) -> dict[str, Any]:
    """The same profile of another tree, in a child process with that tree first on the path."""
    env = {**os.environ, "PYTHONPATH": str(tree)}
    cmd = [sys.executable, __file__, str(args.worlds), "--rules", args.rules, "--seed",
           str(args.seed), "--count", str(args.count), "--strategy", args.strategy, "--json"]
    out = subprocess.run(cmd, env=env, capture_output=True, text=True, check=True)
    return dict(json.loads(out.stdout))


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("worlds", type=Path)
    parser.add_argument("--rules", default="paper1985")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--count", type=int, default=20)
    parser.add_argument("--strategy", default="volume")
    parser.add_argument("--before", type=Path, metavar="DIR")
    parser.add_argument("--json", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.json:  # a child of --before: this tree is first on the path
        print(json.dumps(profile(args.worlds, args.rules, args.seed, args.count, args.strategy)))
        return 0
    columns = []
    if args.before:
        columns.append(("before", _child(args.before, args)))
    sys.path.insert(0, str(ROOT))
    columns.append(("now", profile(args.worlds, args.rules, args.seed, args.count,
                                   args.strategy)))
    print(f"{args.worlds} --rules {args.rules} --seed {args.seed}, {args.count} worlds")
    head = " | ".join(f"{name} % | {name} ms/run" for name, _ in columns)
    print(f"| function | {head} |")
    print("|---|" + "---|" * (2 * len(columns)))
    for label, _, _ in FUNCTIONS:
        cells = []
        for _, col in columns:
            sec = col["seconds"][label]
            total, runs = float(col["total_s"]), int(col["runs"])
            cells.append(f"{100 * sec / total:5.1f} | {1000 * sec / runs:6.1f}")
        print(f"| {label.strip()} | " + " | ".join(cells) + " |")
    cpu = " | ".join(f"{name} {1000 * float(c['cpu_s']) / int(c['runs']):.0f} ms"
                     for name, c in columns)
    print(f"CPU per run with the profiler's overhead: {cpu}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
