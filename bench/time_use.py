"""Where simulated time goes, by activity, over a folder of worlds (issue 24): run by hand.

`python bench/time_use.py FOLDER SEED RULES`: mean seconds per exposed run of scans, auger and
air-knife cutting, the pass motions, the tool-rack visits (90 s each) and stowing.
"""
import sys
from collections import defaultdict
from pathlib import Path

from rex_bt.record.event_kinds import CommandEvent, MotionEvent, ToolChangeEvent
from rex_bt.run.config import RunConfig
from rex_bt.run.runner import run_scenario
from rex_bt.world.scenario import load_scenario


class Use:
    def __init__(self): self.t = defaultdict(float); self.tool = None
    def __call__(self, ev):
        p = ev.payload
        if isinstance(p, CommandEvent):
            self.tool = p.tool
            self.t["scan" if p.tool == "scanner" else f"cmd_{p.tool}"] += p.duration_s
        elif isinstance(p, MotionEvent):
            if p.swept is not None:
                if p.motion.tool != "scanner":
                    self.t[f"motion_{p.motion.tool}"] += p.motion.duration_s
            else:
                self.t["stow_or_move"] += p.motion.duration_s
        elif isinstance(p, ToolChangeEvent):
            self.t["change_total"] += p.duration_s
            self.t["changes"] += 1

folder, seed, rules = Path(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
tot = defaultdict(float); n = 0
for w in sorted(folder.glob("*.yaml")):
    u = Use()
    r = run_scenario(load_scenario(w), RunConfig(rules=rules, seed=seed), listeners=[u])
    if r.outcome != "exposed": continue
    n += 1
    t = u.t
    cut = {k: t[f"cmd_{k}"] - t[f"motion_{k}"] for k in ("primary", "secondary")}
    row = {"scans": t["scan"], "auger cutting": cut["primary"], "air knife cutting": cut["secondary"],
           "pass motions": t["motion_primary"] + t["motion_secondary"],
           "tool changes (rack)": t["changes"] * 90.0,
           "stowing and other moves": t["stow_or_move"], "sim": r.stats.sim_time_s}
    row["rest"] = row["sim"] - sum(v for k, v in row.items() if k != "sim")
    for k, v in row.items(): tot[k] += v
print(f"{n} exposed runs; mean s per run:")
for k, v in tot.items(): print(f"  {k:26s} {v / n:8.1f}  ({100 * v / tot['sim']:.1f} %)")
