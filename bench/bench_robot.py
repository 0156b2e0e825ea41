"""Machine-layer benchmark, run by hand: `python bench/bench_robot.py`.

Peers: `pip install pin-pink daqp python-fcl toppra`. Each figure sits beside a peer library's,
measured in the same run on the same problems.
"""

from __future__ import annotations

import time
import warnings
from collections.abc import Callable

import numpy as np

from robot.clearance import Box, ClearanceChecker
from robot.ik import ToolIk
from robot.model import RexArm, TruckPlacement
from robot.motion import MotionPlan, ToolTarget, limits_of, plan_motion
from robot.trajectory import check_limits, plan_segments

warnings.filterwarnings("ignore")
L = 1.524
SITE = Box((0.0, 0.0, -L), (L, L, 0.0), "site")


def rate(fn: Callable[[], object], n: int) -> float:
    t0 = time.perf_counter()
    for _ in range(n):
        fn()
    return n / (time.perf_counter() - t0)


def line(what: str, ours: float, peer: float, peer_name: str, unit: str = "/s") -> None:
    print(f"{what:<34} ours {ours:10.0f}{unit}   {peer_name} {peer:10.0f}{unit}   "
          f"ratio {ours / peer:6.2f}x")


def bench_ik(arm: RexArm, n: int = 200) -> None:
    import pink
    from pink.tasks import FrameTask

    rng = np.random.default_rng(0)
    fid = arm.tcp_frame("primary")
    goals_q = rng.uniform(0.8 * arm.q_lower, 0.8 * arm.q_upper, size=(n, 7))
    seeds = np.clip(goals_q + rng.normal(0.0, 0.1, size=(n, 7)), arm.q_lower, arm.q_upper)
    goals = [arm.frame_pose_in_site(q, fid) for q in goals_q]
    ik = ToolIk(arm)
    ours_ok = 0

    def ours() -> None:
        nonlocal ours_ok
        for g, s in zip(goals, seeds, strict=True):
            ours_ok += ik.solve("primary", g.translation, g.rotation[:, 2], s, g.rotation).converged

    t_ours = 1.0 / rate(ours, 1) / n
    task = FrameTask("primary_tcp", position_cost=1.0, orientation_cost=1.0)
    data = arm.model.createData()
    pink_ok = 0

    def peer() -> None:
        nonlocal pink_ok
        for g, s in zip(goals, seeds, strict=True):
            task.set_target(g)
            q = s.copy()
            for _ in range(100):
                conf = pink.Configuration(arm.model, data, q)
                err = task.compute_error(conf)
                if np.linalg.norm(err[:3]) < 5e-4 and np.linalg.norm(err[3:]) < 1e-3:
                    pink_ok += 1
                    break
                v = pink.solve_ik(conf, [task], dt=1.0, solver="daqp", damping=1e-6)
                q = conf.integrate(v, 1.0)

    t_peer = 1.0 / rate(peer, 1) / n
    line("IK full pose, seeded (solves)", 1 / t_ours, 1 / t_peer, "pink")
    print(f"{'':<34} success ours {ours_ok}/{n}, pink {pink_ok}/{n}")


def bench_distance(n: int = 20000) -> None:
    import coal
    import fcl

    rng = np.random.default_rng(1)
    poses = rng.uniform(-1.5, 1.5, size=(n, 3))
    b1, b2 = coal.Box(1.0, 0.5, 0.3), coal.Box(0.4, 0.4, 2.0)
    t_id = coal.Transform3s()
    tfs = [coal.Transform3s(np.eye(3), p) for p in poses]
    req, res = coal.DistanceRequest(), coal.DistanceResult()

    def ours() -> None:
        for tf in tfs:
            res.clear()
            coal.distance(b1, t_id, b2, tf, req, res)

    o1 = fcl.CollisionObject(fcl.Box(1.0, 0.5, 0.3), fcl.Transform())
    objs = [fcl.CollisionObject(fcl.Box(0.4, 0.4, 2.0), fcl.Transform(p)) for p in poses]
    freq = fcl.DistanceRequest()

    def peer() -> None:
        for o in objs:
            fcl.distance(o1, o, freq, fcl.DistanceResult())

    line("box-box distance (queries)", rate(ours, 1) * n, rate(peer, 1) * n, "python-fcl")


def bench_clearance(arm: RexArm, n: int = 2000) -> None:
    rng = np.random.default_rng(2)
    qs = rng.uniform(arm.q_lower, arm.q_upper, size=(n, 7))
    pipe = Box((0.0, 0.9, -1.3), (L, 1.0, -1.2), "target", 0.0)
    obst = Box((0.7, 0.0, -0.86), (0.8, L, -0.76), "obstruction", 0.15)
    ck = ClearanceChecker(arm, "primary", [pipe, obst], [Box((0.2, 0.2, -0.6), (0.6, 0.6, 0.0))],
                          SITE)
    r = rate(lambda: ck.check_path(qs, stop_at_first=False), 1) * n
    print(f"{'whole-arm clearance (configs)':<34} ours {r:10.0f}/s   (all rules, no peer)")


def bench_trajectory(arm: RexArm, n: int = 200) -> None:
    import toppra
    import toppra.algorithm as algo
    import toppra.constraint as constraint

    rng = np.random.default_rng(3)
    chains = [rng.uniform(0.8 * arm.q_lower, 0.8 * arm.q_upper, size=(5, 7)) for _ in range(n)]
    limits = limits_of(arm)
    ours_s = [0.0]

    def ours() -> None:
        for w in chains:
            ours_s[0] += plan_segments(w, limits).duration_s

    vlim = np.vstack([-arm.v_max, arm.v_max]).T
    alim = np.vstack([-arm.a_max, arm.a_max]).T
    peer_s = [0.0]

    def peer() -> None:
        for w in chains:
            path = toppra.SplineInterpolator(np.linspace(0, 1, len(w)), w)
            inst = algo.TOPPRA([constraint.JointVelocityConstraint(vlim),
                                constraint.JointAccelerationConstraint(alim)], path,
                               parametrizer="ParametrizeConstAccel")
            traj = inst.compute_trajectory()
            peer_s[0] += traj.duration if traj is not None else np.nan

    line("time parameterisation (plans)", rate(ours, 1) * n, rate(peer, 1) * n, "toppra")
    print(f"{'':<34} mean duration ours {ours_s[0] / n:.2f} s (jerk-limited, rest at waypoints), "
          f"toppra {peer_s[0] / n:.2f} s (no jerk limit, spline)")


def bench_plan_motion(arm: RexArm, n: int = 100) -> None:
    down = (0.0, 0.0, -1.0)
    free = [Box((0.1, 0.1, -0.7), (0.7, 0.7, 0.0), "hole")]
    obst = [Box((0.0, 0.9, -1.3), (L, 1.0, -1.2), "target", 0.0)]
    start = plan_motion(arm, "primary", arm.q_stow, [ToolTarget((0.3, 0.3, -0.4), down)], obst,
                        free, SITE)
    assert isinstance(start, MotionPlan)
    rng = np.random.default_rng(4)
    jobs = [[ToolTarget((float(x), float(y), -0.5), down) for x, y in rng.uniform(0.2, 0.6, (4, 2))]
            for _ in range(n)]
    best = np.inf
    for _ in range(3):  # shared machine: take the fastest of three passes
        t0 = time.perf_counter()
        plans = [plan_motion(arm, "primary", start.q_end, j, obst, free, SITE) for j in jobs]
        best = min(best, time.perf_counter() - t0)
    ok = [p for p in plans if isinstance(p, MotionPlan)]
    samples = sum(p.samples for p in ok) / max(1, len(ok))
    print(f"{'plan_motion, 4-target element':<34} {best / n * 1e3:.2f} ms per call "
          f"({len(ok)}/{n} planned, {samples:.0f} clearance samples each)")


def bench_check_limits(arm: RexArm, n: int = 200) -> None:
    rng = np.random.default_rng(5)
    limits = limits_of(arm)
    trajs = [plan_segments(rng.uniform(0.8 * arm.q_lower, 0.8 * arm.q_upper, size=(5, 7)), limits)
             for _ in range(n)]
    t0 = time.perf_counter()
    for traj in trajs:
        check_limits(traj, limits, dt_s=0.1)
    us = (time.perf_counter() - t0) / n * 1e6
    mean_s = sum(t.duration_s for t in trajs) / n
    print(f"{'check_limits every 0.1 s':<34} {us:.0f} us per {mean_s:.0f} s trajectory")


def main() -> None:
    arm = RexArm.load(TruckPlacement(-0.9, 0.762, 0.0))
    bench_ik(arm)
    bench_distance()
    bench_clearance(arm)
    bench_trajectory(arm)
    bench_plan_motion(arm)
    bench_check_limits(arm)


if __name__ == "__main__":
    main()
