"""Motion time before and after blending waypoints (rulebook `motion.blend_waypoints`).

Run by hand: `python bench/bench_blend.py [WORLD ...] [--rules NAME] [--strategy S]`. Each world
is run twice in this process under the same rulebook, once as shipped (rest to rest at every
waypoint) and once with a temporary copy that sets `motion: {blend_waypoints: true}`. Printed
per world and tool: the total duration of the arm's motions (the `motion` events, stows
included), the simulated time, strikes, outcome and exposure, the vias the passes went through
moving, and the after/before ratios.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from collections import defaultdict
from importlib import resources
from pathlib import Path
from typing import Any

import rex_bt.machine as machine_module
from rex_bt.knowledge.rulebook import SHIPPED
from rex_bt.record.events import Event
from rex_bt.run.config import RunConfig
from rex_bt.run.runner import run_scenario
from rex_bt.world.scenario import load_scenario
from robot.motion import MotionPlan

ROOT = Path(__file__).resolve().parent.parent
WORLDS = ("worlds/rex_field.yaml", "worlds/paper_example.yaml")
TOOLS = ("scanner", "primary", "secondary")


def blending_copy(rules: str, directory: Path) -> Path:
    """A copy of the rulebook `rules` (shipped name or file) that blends waypoints."""
    if rules in SHIPPED and not Path(rules).exists():
        text = resources.files("rex_bt.knowledge").joinpath(f"{rules}.yaml").read_text()
    else:
        text = Path(rules).read_text(encoding="utf-8")
    if "\nmotion:" in text:
        raise SystemExit(f"{rules}: already has a motion: section; pass one without it")
    path = directory / f"{Path(rules).stem}_blend.yaml"
    path.write_text(text + "\nmotion:\n  blend_waypoints: true\n", encoding="utf-8")
    return path


def measure(world: str, rules: str | Path, strategy: str) -> dict[str, Any]:
    """Run once; motion seconds per tool, simulated time, strikes, outcome, vias and CPU time."""
    motion_s: dict[str, float] = defaultdict(float)
    vias = [0, 0]

    def on_event(event: Event) -> None:
        if event.kind == "motion":
            motion_s[str(event.data["tool"])] += float(event.data["duration_s"])

    original = machine_module.plan_motion

    def counting(*args: Any, **kwargs: Any) -> Any:
        result = original(*args, **kwargs)
        if isinstance(result, MotionPlan):
            vias[0] += result.vias
            vias[1] += result.vias_blended
        return result

    machine_module.plan_motion = counting  # type: ignore[assignment]
    try:
        t0 = time.process_time()  # CPU: the machine is shared
        result = run_scenario(load_scenario(ROOT / world),
                              RunConfig(strategy=strategy, rules=rules), listeners=[on_event])
        cpu_s = time.process_time() - t0
    finally:
        machine_module.plan_motion = original  # type: ignore[assignment]
    stats = result.stats
    return {"motion_s": dict(motion_s), "sim_s": stats.sim_time_s, "strikes": stats.strikes,
            "outcome": result.outcome, "exposed_pct": stats.target_exposed_pct,
            "vias": vias[0], "vias_blended": vias[1], "cpu_s": cpu_s}


def _ratio(after: float, before: float) -> str:
    return f"{after / before:.3f}" if before > 0 else "-"


def report(world: str, before: dict[str, Any], after: dict[str, Any]) -> None:
    """Print one world's before/after table."""
    print(f"\n{world}")
    print(f"  {'':28} {'rest-to-rest':>12} {'blended':>10} {'ratio':>7}")
    for tool in TOOLS:
        b, a = before["motion_s"].get(tool, 0.0), after["motion_s"].get(tool, 0.0)
        print(f"  {tool + ' motion [s]':28} {b:12.1f} {a:10.1f} {_ratio(a, b):>7}")
    b_all, a_all = sum(before["motion_s"].values()), sum(after["motion_s"].values())
    print(f"  {'all motion [s]':28} {b_all:12.1f} {a_all:10.1f} {_ratio(a_all, b_all):>7}")
    print(f"  {'simulated time [s]':28} {before['sim_s']:12.1f} {after['sim_s']:10.1f} "
          f"{_ratio(after['sim_s'], before['sim_s']):>7}")
    for key, label in (("strikes", "strikes"), ("outcome", "outcome"),
                       ("exposed_pct", "target exposed [%]")):
        print(f"  {label:28} {before[key]!s:>12} {after[key]!s:>10}")
    print(f"  {'vias passed moving':28} {'0':>12} {after['vias_blended']:>4} of {after['vias']:<3}")
    print(f"  {'CPU time [s]':28} {before['cpu_s']:12.1f} {after['cpu_s']:10.1f}")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("worlds", nargs="*", default=list(WORLDS))
    parser.add_argument("--rules", default="paper1985")
    parser.add_argument("--strategy", default="volume")
    args = parser.parse_args()
    print(f"rulebook {args.rules} vs the same + motion.blend_waypoints; strategy {args.strategy}")
    with tempfile.TemporaryDirectory() as tmp:
        blend = blending_copy(args.rules, Path(tmp))
        for world in args.worlds:
            before = measure(world, args.rules, args.strategy)
            after = measure(world, blend, args.strategy)
            report(world, before, after)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
