"""Where a run's time goes: a pyinstrument profile of `rex run` reduced to a few shares.

Run by hand: `python bench/profile_run.py [WORLD] [--strategy S] [--tree FILE]`. The whole
command (`rex_bt.cli.main`, imports included) is sampled in this process; each line is the
inclusive share of one function (its outermost calls only), so nested lines overlap. The
shares, not the seconds, are comparable across a loaded machine's runs.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import sys
import time
from pathlib import Path

from pyinstrument import Profiler
from pyinstrument.frame import Frame

ROOT = Path(__file__).resolve().parent.parent
# (label, function name, file suffix): what issue 15's note reports shares of.
BUCKETS = (
    ("run_scenario", "run_scenario", "rex_bt/run/runner.py"),
    ("plan_motion", "plan_motion", "robot/motion.py"),
    ("  IK (ToolIk.solve)", "solve", "robot/ik.py"),
    ("  clearance (check_path)", "check_path", "robot/clearance.py"),
    ("  soil boxes", "soil_boxes", "robot/"),  # robot/boxes.py (robot/clearance.py before)
    ("  timing (plan_segments)", "plan_segments", "robot/trajectory.py"),
    ("  limits (check_limits)", "check_limits", "robot/trajectory.py"),
    ("ground advance", "advance", "rex_bt/sim/site.py"),
    ("world model (integrate)", "integrate", "rex_bt/world_model/model.py"),
    ("tree snapshot per tick", "tree_snapshot", "rex_bt/record/tree_data.py"),  # before session 4
    ("tree snapshot per tick", "snapshot_of", "rex_bt/record/tree_data.py"),  # since
)


def _inclusive(frame: Frame, name: str, suffix: str) -> float:
    """Time in outermost frames of function `name` from a file ending in `suffix`."""
    path = (frame.file_path or "").replace("\\", "/")
    inside = path.endswith(suffix) or (suffix.endswith("/") and suffix in path)  # a folder
    if frame.function == name and inside:
        return frame.time
    return sum(_inclusive(child, name, suffix) for child in frame.children)


def _import_time(frame: Frame) -> float:
    """Time under importlib's _find_and_load (outermost only): the imports."""
    path = (frame.file_path or "").replace("\\", "/")
    if frame.function == "_find_and_load" and "_bootstrap" in path:
        return frame.time
    return sum(_import_time(child) for child in frame.children)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("world", nargs="?", default="worlds/paper_example.yaml")
    parser.add_argument("--strategy", default="volume")
    parser.add_argument("--tree", type=Path, help="also write pyinstrument's text tree here")
    args = parser.parse_args()
    sys.path.insert(0, str(ROOT))
    # Wall-clock sampling: a CPU-time timer is read on every call and distorts the shares far
    # more than a loaded machine's preemption does (which falls on the code at random).
    profiler = Profiler(interval=0.001)
    cpu0 = time.process_time()
    profiler.start()
    from rex_bt import cli

    with contextlib.redirect_stdout(io.StringIO()):
        code = cli.main(["run", args.world, "--strategy", args.strategy, "--json"])
    profiler.stop()
    cpu_s = time.process_time() - cpu0
    session = profiler.last_session
    assert session is not None
    root = session.root_frame()
    assert root is not None
    total = root.time
    print(f"{args.world} --strategy {args.strategy}: exit {code}, {total:.2f} s sampled wall "
          f"({cpu_s:.2f} s CPU with the profiler's overhead)")
    print(f"  {'imports':28} {100 * _import_time(root) / total:5.1f} %")
    shares: dict[str, float] = {}  # a label may name a function under two names (renamed)
    for label, name, suffix in BUCKETS:
        shares[label] = shares.get(label, 0.0) + _inclusive(root, name, suffix)
    for label, seconds in shares.items():
        print(f"  {label:28} {100 * seconds / total:5.1f} %  {seconds:6.2f} s")
    if args.tree:
        args.tree.write_text(profiler.output_text(show_all=False))
    return 0


if __name__ == "__main__":
    sys.exit(main())
