"""Issue 29's own world: a parallel unmapped plastic line in wet clay, under keyhole, 20 seeds.

`worlds/parallel_plastic_wet_clay.yaml` holds a 4 in plastic line the surface scan cannot see
(30 dB/m of clay), running beside the target where the auger's trench wall passes and the
air-knife slit along the trench's middle does not. The target is 0 strikes across 20 seeds: the
budget has the air knife cut a slit across the trench first (`knowledge/wall_cuts.py`).

Run by hand (about 3 s a run, 40 runs):

    PYTHONPATH=. python bench/parallel_line_seeds.py [--seeds 20] [--rules keyhole]

It prints, for the rulebook as shipped and with its budget lifted (risk.max_strike_probability
1), each seed's outcome, strikes, predicted risk and minutes, then the strikes over the seeds.
Exit status 0 when the shipped rulebook struck nothing, 1 otherwise.
"""

from __future__ import annotations

import argparse
import re
import sys
from importlib import resources
from pathlib import Path

from rex_bt.knowledge.rulebook import Rulebook, parse_rulebook
from rex_bt.run.config import RunConfig
from rex_bt.run.runner import run_scenario
from rex_bt.world.scenario import load_scenario

WORLD = Path(__file__).resolve().parent.parent / "worlds" / "parallel_plastic_wet_clay.yaml"


def rulebook(name: str, lifted: bool) -> Rulebook:
    """The shipped rulebook, or the same with no risk budget."""
    text = resources.files("rex_bt.knowledge").joinpath(f"{name}.yaml").read_text()
    if lifted:
        text = re.sub(r"max_strike_probability: [0-9.]+", "max_strike_probability: 1.0", text)
    return parse_rulebook(text, f"{name}{' (no budget)' if lifted else ''}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=20, help="seeds 1..N")
    parser.add_argument("--rules", default="keyhole", help="a shipped rulebook's name")
    args = parser.parse_args(argv)
    if args.seeds < 1:
        print(f"--seeds: expected a whole number of at least 1, got {args.seeds}",
              file=sys.stderr)
        return 2
    scenario = load_scenario(WORLD)
    struck = {}
    for lifted in (False, True):
        rules = rulebook(args.rules, lifted)
        struck[lifted] = 0
        for seed in range(1, args.seeds + 1):
            stats = run_scenario(scenario, RunConfig(rules=rules, seed=seed,
                                                     strategy="volume")).stats
            struck[lifted] += stats.strikes >= 1
            print(f"{rules.name:22s} seed {seed:2d}: strikes {stats.strikes}, predicted "
                  f"{100 * stats.predicted_strike_risk:.1f} %, {stats.sim_time_s / 60:.1f} min")
    print(f"struck: {struck[False]} of {args.seeds} seeds as shipped, {struck[True]} without "
          "the budget")
    return 0 if struck[False] == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
