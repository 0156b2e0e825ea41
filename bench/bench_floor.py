"""What bounds a run's speed: the CPU outside motion planning, which no planner speed-up removes.

    python bench/bench_floor.py [--worlds 100] [--seed 31] [--every 5] [--strategy volume]

Issue 15's campaign worlds (generated as `rex campaign --random N --seed S` makes them) are run
in this process, one at a time, with the time inside `plan_motion` (outermost calls: IK, the
clearance checks, ruckig timing and the limit check) counted apart. Whatever planning costs, a
run costs at least its CPU outside planning: the tree's ticks, the ground, the world model,
the tools' local planners, the events. So `runs / outside CPU` is the most runs per second a
core can reach if planning cost nothing, the ceiling any planner speed-up works under.

The paper example is measured the same way, beside the imports-only command issue 15 compares a
run with (a subprocess each, in this session): its run with planning taken out, over imports.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from bench_run import ISSUE_BASELINE, ROOT, cpu_s  # the issue's imports-only command


def _counting(fn: Callable[..., Any], spent: list[float]) -> Callable[..., Any]:
    """`fn`, with the CPU of its outermost calls added to spent[0]."""
    depth = [0]

    def wrapped(*args: Any, **kwargs: Any) -> Any:
        depth[0] += 1
        t0 = time.process_time()
        try:
            return fn(*args, **kwargs)
        finally:
            depth[0] -= 1
            if depth[0] == 0:
                spent[0] += time.process_time() - t0

    return wrapped


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--worlds", type=int, default=100)
    parser.add_argument("--seed", type=int, default=31)
    parser.add_argument("--every", type=int, default=5, help="run every K-th world (default 5)")
    parser.add_argument("--strategy", default="volume")
    parser.add_argument("--repeat", type=int, default=3, help="paper processes (min taken)")
    args = parser.parse_args()
    sys.path.insert(0, str(ROOT))
    import rex_bt.machine as machine
    from rex_bt.campaign.plan import generate_worlds
    from rex_bt.run.config import RunConfig
    from rex_bt.run.runner import run_scenario
    from rex_bt.world.scenario import load_scenario

    spent = [0.0]
    machine.plan_motion = _counting(machine.plan_motion, spent)
    with tempfile.TemporaryDirectory() as tmp:
        worlds = generate_worlds(Path(tmp), args.worlds, args.seed, 2)[:: args.every]
        total = planning = 0.0
        for world in worlds:
            scenario = load_scenario(world)
            spent[0] = 0.0
            t0 = time.process_time()
            run_scenario(scenario, RunConfig(strategy=args.strategy))
            total += time.process_time() - t0
            planning += spent[0]
    outside = total - planning
    n = len(worlds)
    which = "all" if args.every == 1 else f"every {args.every}th"
    print(f"{n} of issue 15's worlds (seed {args.seed}, {which}), "
          f"{args.strategy}, paper1985, in-process CPU:")
    print(f"  a run: {total / n:.3f} s, of which planning {planning / n:.3f} s "
          f"({100 * planning / total:.0f} %) and the rest {outside / n:.3f} s")
    print(f"  now {n / total:.2f} runs/s per core; with planning free at most "
          f"{n / outside:.2f} (issue 15's target: 4)")

    paper = [sys.executable, "-m", "rex_bt.cli", "run", "worlds/paper_example.yaml", "--json"]
    imports = [sys.executable, "-c", ISSUE_BASELINE]
    scenario = load_scenario(ROOT / "worlds" / "paper_example.yaml")
    spent[0] = 0.0
    t0 = time.process_time()
    run_scenario(scenario, RunConfig(strategy="volume"))
    paper_run, paper_planning = time.process_time() - t0, spent[0]
    runs, bare = [], []
    for _ in range(args.repeat):  # alternated, the minimum of each
        runs.append(cpu_s(paper)[0])
        bare.append(cpu_s(imports)[0])
    whole, floor = min(runs), min(bare)
    print(f"paper example (volume), CPU: `rex run` {whole:.2f} s, imports-only {floor:.2f} s "
          f"({whole / floor:.2f}x); planning in it {paper_planning:.2f} s of a "
          f"{paper_run:.2f} s run; with planning free at best "
          f"{(whole - paper_planning) / floor:.2f}x (issue 15's target: 2.0x)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
