"""Clearance's per-call cost: a run's check_path and leg_samples calls, replayed through two trees.

Run by hand: `python bench/bench_clearance.py --before DIR [WORLD ...] [--strategy S]`. A run of
each world (default: the paper example) in the before tree records every ClearanceChecker it
builds, every `check_path` call with its report and every `leg_samples` call with its samples.
Each tree then replays them in a fresh process (before, this tree, alternated `--rounds` times):
the CPU time of all the calls (min of `--repeat`, joint-radii caches emptied before each) and how
many answers differ from the recording, repr for repr and byte for byte.
"""

from __future__ import annotations

import argparse
import json
import os
import pickle
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent

_RECORD = r'''
import pickle, sys
import numpy as np
import robot.clearance as cl
import robot.motion as mo
from rex_bt.run.config import RunConfig
from rex_bt.run.runner import run_scenario
from rex_bt.world.scenario import load_scenario
rec = {"checkers": [], "calls": [], "legs": []}
init, check_path = cl.ClearanceChecker.__init__, cl.ClearanceChecker.check_path
leg_samples = mo.leg_samples
def recorded_init(self, arm, tool, obstacles, free_space, site, soil_slack_m=cl.SOIL_SLACK_M):
    init(self, arm, tool, obstacles, free_space, site, soil_slack_m)
    self._bench_id = len(rec["checkers"])
    rec["checkers"].append(
        (arm.placement, tool, list(obstacles), list(free_space), site, soil_slack_m))
def recorded_check_path(self, qs, stop_at_first=True, marks=()):
    report = check_path(self, qs, stop_at_first, marks)
    rec["calls"].append((self._bench_id, np.array(qs, dtype=float), stop_at_first, list(marks),
                         repr(report)))
    return report
def recorded_leg_samples(arm, tool, q_a, q_b, step_m):
    qs = leg_samples(arm, tool, q_a, q_b, step_m)
    rec["legs"].append((arm.placement, tool, np.array(q_a), np.array(q_b), step_m, qs.tobytes()))
    return qs
cl.ClearanceChecker.__init__ = recorded_init
cl.ClearanceChecker.check_path = recorded_check_path
mo.leg_samples = recorded_leg_samples
run_scenario(load_scenario(sys.argv[1]), RunConfig(strategy=sys.argv[2]))
with open(sys.argv[3], "wb") as f:
    pickle.dump(rec, f)
'''

_REPLAY = r'''
import json, pickle, sys, time
from robot.arm_context import JOINT_RADII
from robot.boxes import Lru
from robot.clearance import ClearanceChecker
from robot.leg_sampling import leg_samples
from robot.model import RexArm
with open(sys.argv[1], "rb") as f:
    rec = pickle.load(f)
arms = {}
def arm_of(placement):
    if placement not in arms:
        arms[placement] = RexArm.load(placement)
    return arms[placement]
checkers = [ClearanceChecker(arm_of(p), t, o, f, s, sl) for p, t, o, f, s, sl in rec["checkers"]]
def checks():
    return [checkers[i].check_path(qs, stop, marks) for i, qs, stop, marks, _ in rec["calls"]]
def legs():
    return [leg_samples(arm_of(p), t, a, b, step) for p, t, a, b, step, _ in rec["legs"]]
differ = sum(repr(r) != c[4] for r, c in zip(checks(), rec["calls"], strict=True))
differ += sum(qs.tobytes() != c[5] for qs, c in zip(legs(), rec["legs"], strict=True))
best = {"check_path": 1e9, "leg_samples": 1e9}
for _ in range(int(sys.argv[2])):
    for arm in arms.values():
        arm.context.joint_radii = Lru(JOINT_RADII)
    for name, calls in (("check_path", checks), ("leg_samples", legs)):
        t = time.process_time()
        calls()
        best[name] = min(best[name], time.process_time() - t)
print(json.dumps({"differ": differ, **best}))
'''


def _python(tree: Path, code: str, *args: str) -> str:
    """Run code with tree's packages first on the path; its stdout."""
    env = {**os.environ, "PYTHONPATH": str(tree)}
    done = subprocess.run([sys.executable, "-c", code, *args], cwd=tree, env=env, check=True,
                          capture_output=True, text=True)
    return done.stdout


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("worlds", nargs="*", default=["worlds/paper_example.yaml"])
    parser.add_argument("--before", type=Path, required=True, help="the other tree")
    parser.add_argument("--strategy", default="volume")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--rounds", type=int, default=2)
    args = parser.parse_args()
    trees = {"before": args.before.resolve(), "now": ROOT}
    for world in args.worlds:
        path = str(Path(world).resolve())
        with tempfile.TemporaryDirectory() as tmp:
            record = str(Path(tmp) / "calls.pkl")
            _python(trees["before"], _RECORD, path, args.strategy, record)
            with open(record, "rb") as f:
                rec: dict[str, Any] = pickle.load(f)
            rows = sum(len(c[1]) for c in rec["calls"])
            print(f"{world} ({args.strategy}): {len(rec['calls'])} check_path calls, {rows} rows, "
                  f"{len(rec['legs'])} legs; CPU min of {args.repeat}, alternated")
            for _ in range(args.rounds):
                for name, tree in trees.items():
                    got = json.loads(_python(tree, _REPLAY, record, str(args.repeat)))
                    print(f"  {name:6s} check_path {got['check_path']:.3f} s  "
                          f"leg_samples {got['leg_samples']:.3f} s  answers differing: "
                          f"{got['differ']}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
