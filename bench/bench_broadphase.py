"""coal's broad phase beside the numpy-culled clearance check: the cost of one checked sample.

Run by hand: `python bench/bench_broadphase.py [--samples N]`. Issue 15 suggested a coal
collision manager over the static boxes. Per sample it needs the arm's placements pushed into
coal objects and a manager update from Python before its query, so it is timed here, with only
the closest distance asked of it, against `ClearanceChecker.check_path` on the same samples (all
three rules) in paths of 20, as motion planning calls it. Both in this process, alternated.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import coal
import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from robot.clearance import Box, ClearanceChecker, _tool_geometry  # noqa: E402
from robot.model import RexArm, TruckPlacement  # noqa: E402

SITE = Box((0.0, 0.0, -1.524), (1.524, 1.524, 0.0), "site")
OBSTACLES = [Box((0.0, 0.9, -1.3), (1.524, 1.0, -1.2), "pipe", 0.05),
             Box((0.7, 0.0, -0.86), (0.8, 1.524, -0.76), "cable", 0.15)]
FREE = [Box((0.2, 0.2, -0.6), (0.6, 0.6, 0.0), "hole")]
PATH = 20


def _manager(boxes: list[Box]) -> coal.DynamicAABBTreeCollisionManager:
    manager = coal.DynamicAABBTreeCollisionManager()
    for b in boxes:
        manager.registerObject(coal.CollisionObject(
            coal.Box(np.asarray(b.size, dtype=float)), coal.Transform3s(np.eye(3), b.centre)))
    manager.setup()
    return manager


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=2000)
    args = parser.parse_args()
    arm = RexArm.load(TruckPlacement(-0.9, 0.762, 0.0))
    checker = ClearanceChecker(arm, "primary", OBSTACLES, FREE, SITE)
    static = _manager([*OBSTACLES, *checker.soil.boxes])
    geometry = _tool_geometry(arm, "primary")
    gids = [geometry.gids[i] for i in geometry.moving]
    moving = [coal.CollisionObject(geometry.shapes[i], coal.Transform3s())
              for i in geometry.moving]
    dynamic = coal.DynamicAABBTreeCollisionManager()
    for obj in moving:
        dynamic.registerObject(obj)
    dynamic.setup()
    rng = np.random.default_rng(0)
    qs = np.clip(arm.q_stow + rng.normal(0.0, 0.3, (args.samples, 7)), arm.q_lower, arm.q_upper)

    def broad_phase() -> None:
        for q in qs:
            arm.update_geometry(q)
            placements = arm.collision_data.oMg
            for obj, gid in zip(moving, gids, strict=True):
                p = placements[gid]
                obj.setTransform(coal.Transform3s(p.rotation, p.translation))
            dynamic.update()
            static.distance(dynamic, coal.DistanceCallBackDefault())

    def culled() -> None:
        for k in range(0, len(qs), PATH):
            checker.check_path(qs[k:k + PATH], stop_at_first=False)

    best = {"coal manager": np.inf, "check_path": np.inf}
    for _ in range(3):
        for name, run in (("coal manager", broad_phase), ("check_path", culled)):
            t0 = time.perf_counter()
            run()
            best[name] = min(best[name], (time.perf_counter() - t0) / len(qs) * 1e6)
    print(f"{len(qs)} samples near a hole, best of 3, alternated")
    print(f"  coal DynamicAABBTree manager  {best['coal manager']:6.1f} us/sample  "
          "(closest distance only)")
    print(f"  ClearanceChecker.check_path   {best['check_path']:6.1f} us/sample  "
          f"(all three rules, paths of {PATH})")
    print(f"  manager / check_path          {best['coal manager'] / best['check_path']:6.2f}x")
    return 0


if __name__ == "__main__":
    sys.exit(main())
