"""A campaign's means over exposed runs against the floors (issue 24's targets): run by hand.

`python bench/floor_ratios.py OUT/runs.csv [...]`: per strategy and rulebook, the mean of
sim_time_s / time_floor_s and of excavated_pct / tool_floor_pct, the mean primary share, and
how many runs were truly exposed and struck, over the runs whose outcome is `exposed`.
"""

from __future__ import annotations

import csv
import sys
from collections import defaultdict
from pathlib import Path


def _mean(values: list[float]) -> float:
    return sum(values) / len(values) if values else float("nan")


def main(paths: list[Path]) -> None:
    """Print one line per (file, strategy, rulebook)."""
    for path in paths:
        with path.open(newline="") as f:
            rows = [r for r in csv.DictReader(f) if r["outcome"] == "exposed"]
        groups: defaultdict[tuple[str, str], list[dict[str, str]]] = defaultdict(list)
        for r in rows:
            groups[(r["strategy"], r["rulebook"])].append(r)
        for (strategy, rulebook), rs in sorted(groups.items()):
            time = _mean([float(r["sim_time_s"]) / float(r["time_floor_s"]) for r in rs])
            soil = _mean([float(r["excavated_pct"]) / float(r["tool_floor_pct"]) for r in rs])
            primary = _mean([float(r["primary_pct"]) for r in rs])
            truly = sum(r["true_exposed"] == "True" for r in rs)
            strikes = sum(int(r["strikes"] or 0) for r in rs)
            print(f"{path}  {strategy}/{rulebook}: {len(rs)} exposed, {truly} truly, "
                  f"{strikes} strikes; time/floor {time:.3f}, excavated/tool floor {soil:.3f}, "
                  f"primary {primary:.1f} %")


if __name__ == "__main__":
    main([Path(p) for p in sys.argv[1:]])
