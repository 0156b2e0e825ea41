"""Record a campaign's motion plans, then replay them: the same answers bit for bit, and the cost.

    python bench/replay_plans.py record WORLDS RULES COUNT SEED OUT.pkl
    python bench/replay_plans.py check OUT.pkl [--repeat 3]

`record` runs the first COUNT worlds of the folder and keeps every `plan_motion` call the machine
makes (its arguments, and a digest of its answer: duration, end, closest approach and pair,
samples, vias, waypoints, or the failure's reason, message, target, time, pair and leg). `check`
plans each again on a fresh arm of the same placement and says how many answers differ, and the
CPU per call: an exact speed-up of the planners changes the time, never a digest. Record with the
tree before a change (`PYTHONPATH=DIR`) and check with the tree after it.
"""

from __future__ import annotations

import argparse
import pickle
import sys
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent


def digest(result: Any) -> tuple[Any, ...]:
    """What a plan answers, as comparable values (arrays as bytes)."""
    from robot.motion import MotionPlan

    if isinstance(result, MotionPlan):
        return ("plan", result.duration_s, result.q_end.tobytes(), result.min_clearance_m,
                result.closest_pair, result.samples, result.vias, result.vias_blended,
                result.trajectory.waypoints.tobytes(),
                tuple(float(t) for t in result.trajectory.times))
    return ("fail", result.reason, result.message, result.target_index, result.t_s, result.pair,
            result.leg)


def record(worlds: Path, rules: str, count: int, seed: int, out: Path) -> int:
    """Run the worlds and keep every plan the machine asks for; returns how many."""
    import rex_bt.machine as machine
    from rex_bt.run.config import RunConfig
    from rex_bt.run.runner import run_scenario
    from rex_bt.world.scenario import load_scenario

    calls: list[tuple[Any, ...]] = []
    plan = machine.plan_motion

    def recorded(arm: Any, *args: Any, **kwargs: Any) -> Any:
        result = plan(arm, *args, **kwargs)
        calls.append((arm.placement, args, kwargs, digest(result)))
        return result

    machine.plan_motion = recorded
    for path in sorted(worlds.glob("*.yaml"))[:count]:
        run_scenario(load_scenario(path), RunConfig(rules=rules, seed=seed))
    out.write_bytes(pickle.dumps(calls))
    return len(calls)


def check(recorded: Path, repeat: int) -> tuple[int, int, float]:
    """Plan every recorded call again: (calls, answers that differ, best CPU per call [s])."""
    from robot.model import RexArm
    from robot.motion import plan_motion

    calls = pickle.loads(recorded.read_bytes())
    best, differ = float("inf"), 0
    for _ in range(repeat):
        arms: dict[Any, RexArm] = {}
        for placement, *_ in calls:  # arms made first: their loading is not a plan's cost
            arms.setdefault(placement, RexArm.load(placement))
        cpu0, differ = time.process_time(), 0
        for placement, args, kwargs, want in calls:
            differ += digest(plan_motion(arms[placement], *args, **kwargs)) != want
        best = min(best, (time.process_time() - cpu0) / max(len(calls), 1))
    return len(calls), differ, best


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="mode", required=True)
    rec = sub.add_parser("record")
    rec.add_argument("worlds", type=Path)
    rec.add_argument("rules")
    rec.add_argument("count", type=int)
    rec.add_argument("seed", type=int)
    rec.add_argument("out", type=Path)
    chk = sub.add_parser("check")
    chk.add_argument("recorded", type=Path)
    chk.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    sys.path.insert(0, str(ROOT))
    if args.mode == "record":
        n = record(args.worlds, args.rules, args.count, args.seed, args.out)
        print(f"{n} plans recorded into {args.out}")
        return 0
    n, differ, per_call = check(args.recorded, args.repeat)
    print(f"{n} plans, {differ} answers differ, {1e6 * per_call:.0f} us CPU a plan (best of "
          f"{args.repeat})")
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main())
