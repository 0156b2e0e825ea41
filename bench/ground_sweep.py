"""Sweep the map's error and the radar's miss rate (issue 13); print a table, save a plot.

Run by hand (minutes): `PYTHONPATH=. python bench/ground_sweep.py docs/ground_sweep.png`.
The world is the paper's site in a realistic ground: the steel gas main mapped `offset` off its
line (claiming 3 in) and a 3 in plastic water line mapped with the same error; the soil's radar
attenuation sets how often radar misses the plastic line.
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
SEEDS = (0, 1)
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
    """Run the sweep under `improved` (volume control) and print one row per cell."""
    rows = []
    print("offset_ft  radar_miss  strikes  undetected  misplaced  planner  excavated%  exposed%")
    for att in ATTENUATIONS_DB_M:
        miss = radar_miss(att)
        for off in OFFSETS_FT:
            runs = [run_scenario(load_scenario_text(WORLD.format(att=att, off=-off)),
                                 RunConfig(strategy="volume", rules="improved", seed=s)).stats
                    for s in SEEDS]
            n = len(runs)
            row = (off, miss, sum(r.strikes for r in runs) / n,
                   sum(r.strikes_undetected for r in runs) / n,
                   sum(r.strikes_misplaced for r in runs) / n,
                   sum(r.strikes_planner for r in runs) / n,
                   sum(r.excavated_pct for r in runs) / n,
                   sum(r.target_exposed_pct for r in runs) / n)
            rows.append(row)
            print("  ".join(f"{v:9.2f}" for v in row), flush=True)
    if out is not None:
        _plot(rows, Path(out))


def _plot(rows: list[tuple[float, ...]], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(9, 3.6))
    for miss in sorted({r[1] for r in rows}):
        mine = [r for r in rows if r[1] == miss]
        label = f"radar misses plastic {100 * miss:.0f} %"
        ax1.plot([r[0] for r in mine], [r[2] for r in mine], "o-", label=label)
        ax2.plot([r[0] for r in mine], [r[6] for r in mine], "o-", label=label)
    ax1.set(xlabel="map error [ft] (map claims 3 in)", ylabel="strikes per run")
    ax2.set(xlabel="map error [ft] (map claims 3 in)", ylabel="excavated [% of site]")
    ax1.legend(fontsize=8)
    fig.suptitle("improved rules, realistic ground: what a worse survey costs", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    print(f"plot: {path}")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else None)
