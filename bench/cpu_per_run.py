"""CPU seconds per run, in one process after a warm run: run by hand.

`python bench/cpu_per_run.py FOLDER RULES N [SEED]`: `run_scenario` over the first N worlds of
FOLDER (sorted) with RULES and SEED (default 21), timed by `time.process_time` after one warm
run, so imports and first-call costs are left out. For a before/after ratio, run it alternated
with an earlier tree first on the path (`PYTHONPATH=DIR python bench/cpu_per_run.py ...`, DIR
from `git archive` and `python -m compileall DIR/rex_bt DIR/robot`); the first line names the
tree that ran.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import rex_bt
from rex_bt.run.config import RunConfig
from rex_bt.run.runner import run_scenario
from rex_bt.world.scenario import load_scenario


def main(folder: Path, rules: str, n: int, seed: int) -> None:
    """Print the tree and its mean CPU seconds per run."""
    worlds = sorted(folder.glob("*.yaml"))[:n]
    run_scenario(load_scenario(worlds[0]), RunConfig(rules=rules, seed=seed))  # warm
    start = time.process_time()
    for world in worlds:
        run_scenario(load_scenario(world), RunConfig(rules=rules, seed=seed))
    print(f"{Path(rex_bt.__file__).parent.parent}: "
          f"{(time.process_time() - start) / len(worlds):.3f} s CPU per run over {len(worlds)}")


if __name__ == "__main__":
    main(Path(sys.argv[1]), sys.argv[2], int(sys.argv[3]),
         int(sys.argv[4]) if len(sys.argv) > 4 else 21)
