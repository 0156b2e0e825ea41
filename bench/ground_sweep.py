"""Sweep the map's error and the radar's miss rate (issue 13); print a table, save a plot.

Run by hand (tens of minutes): `PYTHONPATH=. python bench/ground_sweep.py docs/ground_sweep.png`.
The world is the paper's site in a realistic ground: the steel gas main mapped `offset` off its
line (claiming 3 in) and a 3 in plastic water line mapped with the same error; the soil's radar
attenuation sets how often radar misses the plastic line. Each cell runs under the rulebooks
`RULES` lists (`keyhole`: the slit before the auger; add `improved` for the paper's digging with
the scan trusted over the map), one seed per cell: an illustration, not a statistic.
"""

from __future__ import annotations

import sys
from pathlib import Path

from rex_bt.run.config import RunConfig
from rex_bt.run.runner import run_scenario
from rex_bt.sim.realistic import detection_probability
from rex_bt.world.scenario import DEFAULT_SENSORS, load_scenario_text

OFFSETS_FT = (0.0, 0.5, 1.0, 2.0)
ATTENUATIONS_DB_M = (2.0, 16.0, 24.0)
SEEDS = (0,)
RULES = ("keyhole",)
WORLD = """name: sweep
units: ft
site: {{length_x: 5, width_y: 5, depth: 5}}
ground: {{sensing: realistic, radar_attenuation_db_per_m: {att}, clutter_per_m2: 0.3}}
objects:
  - name: gas_main
    role: target
    material: steel
    two_point: {{from: [0, 3, 4], to: [5, 3, 4], section: [4 in, 4 in]}}
    map: {{uncertainty: 3 in, offset: [0, {off}, 0]}}
  - name: water_line
    role: obstruction
    material: plastic
    two_point: {{from: [2.5, 0, 2.5], to: [2.5, 5, 2.5], section: [3 in, 3 in]}}
    map: {{uncertainty: 3 in, offset: [{off}, 0, 0]}}
"""


def radar_miss(att_db_m: float) -> float:
    """Radar's chance to miss the 3 in plastic line from the surface scan (2.4 ft down)."""
    world = load_scenario_text(WORLD.format(att=att_db_m, off=0.0))
    line = world.objects[1]
    r = 0.1 - line.bounds.hi[2]
    return 1.0 - detection_probability(DEFAULT_SENSORS["radar"], "plastic", line.bounds.size[2],
                                       r, world.physics)


def main(out: str | None) -> None:
    """Run the sweep under each rulebook (volume control) and print one row per cell."""
    rows = []
    print("rules     offset_ft  radar_miss  strikes  undetected  misplaced  planner  excavated%  "
          "exposed%  minutes")
    for k, rules in enumerate(RULES):
        for att in ATTENUATIONS_DB_M:
            miss = radar_miss(att)
            for off in OFFSETS_FT:
                runs = [run_scenario(load_scenario_text(WORLD.format(att=att, off=-off)),
                                     RunConfig(strategy="volume", rules=rules, seed=s)).stats
                        for s in SEEDS]
                n = len(runs)
                row = (float(k), off, miss, sum(r.strikes for r in runs) / n,
                       sum(r.strikes_undetected for r in runs) / n,
                       sum(r.strikes_misplaced for r in runs) / n,
                       sum(r.strikes_planner for r in runs) / n,
                       sum(r.excavated_pct for r in runs) / n,
                       sum(r.target_exposed_pct for r in runs) / n,
                       sum(r.sim_time_s for r in runs) / n / 60.0)
                rows.append(row)
                print(f"{rules:9s} " + "  ".join(f"{v:9.2f}" for v in row[1:]), flush=True)
    if out is not None:
        _plot(rows, Path(out))


def _plot(rows: list[tuple[float, ...]], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(12, 3.8))
    panels = ((3, "strikes per run"), (7, "excavated [% of site]"), (9, "simulated time [min]"))
    colours = ("tab:blue", "tab:orange", "tab:red")
    for k, rules in enumerate(RULES):
        style = "o--" if rules == "improved" else "s-"
        for colour, miss in zip(colours, sorted({r[2] for r in rows}), strict=False):
            mine = [r for r in rows if r[0] == k and r[2] == miss]
            label = f"{rules}, radar misses plastic {100 * miss:.0f} %"
            for ax, (col, _) in zip(axes, panels, strict=True):
                ax.plot([r[1] for r in mine], [r[col] for r in mine], style, color=colour,
                        label=label)
    for ax, (_, name) in zip(axes, panels, strict=True):
        ax.set(xlabel="map error [ft] (map claims 3 in)", ylabel=name)
    axes[0].set_ylim(bottom=0.0, top=max(1.0, *(r[3] for r in rows)))
    axes[0].legend(fontsize=7)
    fig.suptitle(f"realistic ground, {', '.join(RULES)} rules: what a worse survey costs",
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    print(f"plot: {path}")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else None)
