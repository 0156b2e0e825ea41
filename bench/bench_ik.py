"""IK's per-solve cost on a recorded run's solves, against an earlier tree's solver.

Run by hand: `python bench/bench_ik.py [WORLD] [--strategy S] [--rules R] [--before DIR]`.
The run is made once in this process with `ToolIk.solve` wrapped to record every call (tool,
position, axis, seed, rotation, the solver's settings); then the calls are replayed through this
tree's `robot.ik` and, with `--before`, through DIR's `robot/ik.py` loaded as a separate module
(on this tree's robot.model, so only ik.py differs),
alternated, min of `--repeat` CPU times (time.process_time). Every replayed result is compared
with the recorded one: q byte for byte, and converged, reason, errors, iterations, attempts.
With `--before` and `--rounds N` the whole run is timed too: N rounds of one child process per
tree, alternated, each timing `run_scenario` in-process three times (min).

The notes' "world 96" (the slowest of issue 15's campaign, 2,536 ticks) is
`rex new-world --seed 96 --obstructions 2 --out w96.yaml`.
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import subprocess
import sys
import time
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import robot.ik as ik_now  # noqa: E402
from rex_bt.run.config import RunConfig  # noqa: E402
from rex_bt.run.runner import run_scenario  # noqa: E402
from rex_bt.world.scenario import load_scenario  # noqa: E402

Call = tuple[Any, tuple[int, int, int], tuple[Any, ...], Any]  # arm, settings, args, result


def record(world: Path, strategy: str, rules: str) -> tuple[list[Call], float]:
    """Every ToolIk.solve call of one run, with its result; and the run's CPU time [s]."""
    calls: list[Call] = []
    original = ik_now.ToolIk.solve

    def recording(self: ik_now.ToolIk, *args: Any) -> ik_now.IkResult:
        copied = tuple(None if a is None else (a if isinstance(a, str) else np.array(a))
                       for a in args)
        result = original(self, *args)
        calls.append((self.arm, (self.max_iterations, self.restarts, self.seed), copied, result))
        return result

    ik_now.ToolIk.solve = recording  # type: ignore[method-assign, assignment]
    try:
        t0 = time.process_time()
        run_scenario(load_scenario(world), RunConfig(strategy=strategy, rules=rules))
        cpu = time.process_time() - t0
    finally:
        ik_now.ToolIk.solve = original  # type: ignore[method-assign]
    return calls, cpu


def load_ik(tree: Path) -> ModuleType:
    """`robot/ik.py` of another source tree as a module of its own (its robot.model is ours)."""
    spec = importlib.util.spec_from_file_location("ik_before", tree / "robot" / "ik.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up there
    spec.loader.exec_module(module)
    return module


def replay(module: ModuleType, calls: list[Call]) -> tuple[float, int]:
    """CPU time [s] of replaying every call through `module`'s ToolIk; count of mismatches."""
    solvers: dict[tuple[int, tuple[int, int, int]], Any] = {}
    for arm, settings, _, _ in calls:
        solvers.setdefault((id(arm), settings), module.ToolIk(arm, *settings))
    bad = 0
    t0 = time.process_time()
    results = [solvers[(id(arm), settings)].solve(*args) for arm, settings, args, _ in calls]
    cpu = time.process_time() - t0
    for (_, _, _, want), got in zip(calls, results, strict=True):
        same = (got.q.tobytes() == want.q.tobytes() and got.converged == want.converged
                and got.reason == want.reason and got.iterations == want.iterations
                and got.attempts == want.attempts
                and np.float64(got.position_error_m).tobytes()
                == np.float64(want.position_error_m).tobytes()
                and np.float64(got.axis_error_rad).tobytes()
                == np.float64(want.axis_error_rad).tobytes())
        bad += not same
    return cpu, bad


RUN_CPU = """
import sys, time
from rex_bt.run.config import RunConfig
from rex_bt.run.runner import run_scenario
from rex_bt.world.scenario import load_scenario
world, strategy, rules = sys.argv[1:4]
best = float("inf")
for _ in range(3):
    t0 = time.process_time()
    run_scenario(load_scenario(world), RunConfig(strategy=strategy, rules=rules))
    best = min(best, time.process_time() - t0)
print(best)
"""


def run_cpu(tree: Path, world: str, strategy: str, rules: str) -> float:
    """The least CPU time [s] of three in-process runs of `tree`'s run_scenario, in a child."""
    out = subprocess.run([sys.executable, "-c", RUN_CPU, str(Path(world).resolve()), strategy,
                          rules], cwd=tree, env={**os.environ, "PYTHONPATH": str(tree)},
                         capture_output=True, text=True, check=True)
    return float(out.stdout.split()[-1])


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("world", nargs="?", default="worlds/paper_example.yaml")
    parser.add_argument("--strategy", default="volume")
    parser.add_argument("--rules", default="paper1985")
    parser.add_argument("--before", type=Path, help="an earlier source tree to replay against")
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--rounds", type=int, default=0, help="whole runs: rounds per tree")
    args = parser.parse_args()
    calls, recorded_cpu = record(Path(args.world), args.strategy, args.rules)
    its = sum(c[3].iterations for c in calls)
    print(f"{args.world} {args.strategy} {args.rules}: {len(calls)} solves, {its} iterations "
          f"recorded; the run took {recorded_cpu:.2f} s CPU")
    modules = {"now": ik_now}
    if args.before:
        modules["before"] = load_ik(args.before)
    best = {name: float("inf") for name in modules}
    for _ in range(args.repeat):
        for name, module in modules.items():
            cpu, bad = replay(module, calls)
            best[name] = min(best[name], cpu)
            if bad:
                print(f"  {name}: {bad} of {len(calls)} results differ from the recorded ones")
    for name, cpu in best.items():
        print(f"  {name:6}: {cpu:.3f} s CPU for all solves, {1e6 * cpu / len(calls):.1f} us a "
              f"solve (min of {args.repeat})")
    if "before" in best:
        print(f"  now / before: {best['now'] / best['before']:.3f}")
    if args.before and args.rounds:
        runs: dict[str, list[float]] = {"now": [], "before": []}
        for _ in range(args.rounds):
            for name, tree in (("before", args.before), ("now", ROOT)):
                runs[name].append(run_cpu(tree, args.world, args.strategy, args.rules))
        for name, times in runs.items():
            print(f"  run_scenario {name:6}: {min(times):.3f} s CPU (min of {3 * args.rounds}; "
                  f"each round's min: {', '.join(f'{t:.3f}' for t in times)})")
        print(f"  run now / before: {min(runs['now']) / min(runs['before']):.3f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
