"""Where simulated time goes, by activity, over a folder of worlds (issue 24): run by hand.

`python bench/time_use.py FOLDER SEED RULES`: mean seconds per exposed run of scans, auger and
air-knife cutting (each pass's swept volume at the tool's rate), the pass motions beyond that
cutting (all of a motion when the tool is placed, then cuts; only what outlasts the cut when a
lance cuts as it moves, `motion.cut_while_moving`), the tool-rack visits (90 s each) and
stowing; beside them the time floor's own parts (its auger and air-knife soil at their rates,
its tool changes and its one scan), so each row reads against what any plan needs.
"""

from __future__ import annotations

import sys
from collections import defaultdict
from pathlib import Path

from rex_bt.record.event_kinds import CommandEvent, MotionEvent, ToolChangeEvent
from rex_bt.record.events import Event
from rex_bt.run.config import RunConfig
from rex_bt.run.runner import run_scenario
from rex_bt.sim.site import SimulatedSite
from rex_bt.world.scenario import load_scenario
from rex_bt.world.scenario_types import Scenario

RACK_VISIT_S = 90.0  # a tool change at the rack


class Use:
    """A listener summing simulated time by what it was spent on [s]."""

    def __init__(self, rates_m3_s: dict[str, float]) -> None:
        self.t: defaultdict[str, float] = defaultdict(float)
        self.rates_m3_s = rates_m3_s

    def __call__(self, event: Event) -> None:
        """Take one event."""
        p = event.payload
        if isinstance(p, CommandEvent):
            self.t["scan" if p.tool == "scanner" else f"cmd_{p.tool}"] += p.duration_s
        elif isinstance(p, MotionEvent):
            if p.swept is None:
                self.t["stow_or_move"] += p.motion.duration_s
            elif p.motion.tool in self.rates_m3_s:
                self.t[f"cut_{p.motion.tool}"] += p.swept.volume / self.rates_m3_s[p.motion.tool]
        elif isinstance(p, ToolChangeEvent):
            self.t["changes"] += 1


def floor_parts(scenario: Scenario) -> dict[str, float]:
    """The time floor's parts [s]: its auger and air-knife soil at their rates, changes, scan."""
    floor, tools = SimulatedSite(scenario, 0).floor, scenario.tools
    return {"auger cutting": floor.primary_m3 / tools.primary.rate_m3_s,
            "air knife cutting": floor.secondary_m3 / tools.secondary.rate_m3_s,
            "tool changes (rack)": floor.tool_changes * tools.tool_change_s,
            "scans": floor.scan_s, "sim": floor.time_s}


def main(folder: Path, seed: int, rules: str) -> None:
    """Print the mean time per exposed run, by what it was spent on."""
    total: defaultdict[str, float] = defaultdict(float)
    least: defaultdict[str, float] = defaultdict(float)
    exposed = 0
    for world in sorted(folder.glob("*.yaml")):
        scenario = load_scenario(world)
        use = Use({n: spec.rate_m3_s for n, spec in scenario.tools.excavators().items()})
        result = run_scenario(scenario, RunConfig(rules=rules, seed=seed), listeners=[use])
        if result.outcome != "exposed":
            continue
        exposed += 1
        t = use.t
        tools = ("primary", "secondary")
        row = {"scans": t["scan"], "auger cutting": t["cut_primary"],
               "air knife cutting": t["cut_secondary"],
               "pass motions beyond cutting": sum(t[f"cmd_{k}"] - t[f"cut_{k}"] for k in tools),
               "tool changes (rack)": t["changes"] * RACK_VISIT_S,
               "stowing and other moves": t["stow_or_move"], "sim": result.stats.sim_time_s}
        row["rest"] = row["sim"] - sum(v for k, v in row.items() if k != "sim")
        for k, v in row.items():
            total[k] += v
        for k, v in floor_parts(scenario).items():
            least[k] += v
    n = max(exposed, 1)
    print(f"{exposed} exposed runs; mean s per run (and the time floor's part):")
    for k, v in total.items():
        print(f"  {k:26s} {v / n:8.1f}  ({100 * v / max(total['sim'], 1e-9):4.1f} %)"
              f"  floor {least[k] / n:6.1f}")


if __name__ == "__main__":
    main(Path(sys.argv[1]), int(sys.argv[2]), sys.argv[3])
