"""The supervisor's handle on the machine: the mounted tool, the arm's state, timed motions.

It turns a command volume into the tool's passes (the tool's local planner in `robot.tools`), each
pass into a checked, timed trajectory (`robot.motion`), and adds the tool's working time. It keeps
the arm's configuration between commands so that every motion starts where the last one ended:
`prepare` only plans; `execute` (the command ran to its end) or `halt_at` (it was stopped part-way)
say what happened, so `q` is always where the arm really is.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from functools import cached_property, partial
from typing import Literal

import numpy as np

from rex_bt.interface import Heading, Samples, TimedMotion, ToolName, WorkPass
from rex_bt.pass_geometry import slices, touching, traverse_s
from rex_bt.rounding import rounded, rounded_rows
from rex_bt.trajectory import sample, then
from rex_bt.world.geometry import Cuboid
from rex_bt.world.scenario_types import SiteSpec
from robot.clearance import Box
from robot.graze import GRAZING_LINKS, Graze, swept_grazes
from robot.model import RexArm, TruckPlacement
from robot.motion import MotionFailure, MotionPlan, ToolTarget, limits_of, plan_motion
from robot.spacing import even_steps
from robot.tools.passes import PassPlan, serpentine, transposed
from robot.tools.planners import local_planner
from robot.tools.registry import NON_DESTRUCTIVE_EXCAVATORS
from robot.trajectory import JointTrajectory, plan_segments

MOTION_SAMPLES_PER_S = 2.0  # how densely motions are recorded for a viewer [1/s]
STOW_LIFT_Z_M = 0.3  # the tool rises to this height above the ground before stowing [m]
GRAZE_SLACK_M = 1.0  # links may pass this deep in soil when asked where they would go [m]


def timed_motion(tool: ToolName | Literal[""], trajectory: JointTrajectory) -> TimedMotion:
    """A trajectory sampled for the event stream: the one way a motion is recorded.

    `MOTION_SAMPLES_PER_S` samples a second; times rounded to 0.1 ms, joints to 1e-5.
    """
    # deferred: most recorded motions are never read (`TimedMotion.deferred`)
    return TimedMotion.deferred(tool, trajectory.duration_s, partial(_samples, trajectory))


def _samples(trajectory: JointTrajectory) -> Samples:
    """`timed_motion`'s samples: (times, joints), rounded."""
    n = max(2, int(trajectory.duration_s * MOTION_SAMPLES_PER_S) + 1)
    times = even_steps(0.0, trajectory.duration_s, n)
    positions = trajectory.sample_positions(times)  # = trajectory.sample(t) at each
    return rounded(times.tolist(), 4), rounded_rows(positions, 5)


@dataclass(frozen=True)
class Prepared:
    """A command made executable: its timed passes and the motions that carry them out."""

    passes: tuple[WorkPass, ...]
    motions: tuple[TimedMotion, ...]
    duration_s: float
    min_clearance_m: float
    worked_heading: Heading  # the tool's own heading (the air knife may plunge instead)
    q_end: np.ndarray

    def pose_at(self, elapsed_s: float) -> np.ndarray:
        """The arm's commanded configuration `elapsed_s` [s] into this command."""
        start = 0.0
        for motion, work_pass in zip(self.motions, self.passes, strict=True):
            if elapsed_s < start + work_pass.duration_s:
                return sample(motion, elapsed_s - start)
            start += work_pass.duration_s
        return np.array(self.motions[-1].q[-1]) if self.motions else np.array(self.q_end)


@dataclass(frozen=True)
class Unworkable:
    """The machine cannot do this command; `reason` says why (unreachable, clearance, limit)."""

    reason: str
    message: str
    # where the links met soil, found when first asked: a planning step of its own, costly,
    # and most failures (the risk budget's trial plans, a lance that plunges instead) never ask
    find_grazes: Callable[[], tuple[Graze, ...]] | None = field(default=None, compare=False,
                                                                repr=False)

    @cached_property
    def grazes(self) -> tuple[Graze, ...]:
        """A link broke the soil rule: the soil in its way, one box per side (issue 24)."""
        return self.find_grazes() if self.find_grazes is not None else ()


def to_box(c: Cuboid, name: str = "", tolerance_m: float = 0.0) -> Box:
    """A supervisor cuboid as the machine layer's plain box."""
    return Box(c.lo, c.hi, name, tolerance_m)


def to_cuboid(b: Box) -> Cuboid:
    """A machine box as a supervisor cuboid."""
    return Cuboid(tuple(map(float, b.lo)), tuple(map(float, b.hi)))  # type: ignore[arg-type]


class Machine:
    """The arm on its truck, with one tool mounted at a time."""

    blend_waypoints = False  # class defaults, for machines saved before the options existed
    serpentine = False
    cut_while_moving = False

    def __init__(
        self, scenario: SiteSpec, arm: RexArm | None = None, blend_waypoints: bool = False,
        find_grazes: bool = False, serpentine: bool = False, cut_while_moving: bool = False,
    ) -> None:
        t = scenario.truck
        self.arm = arm or RexArm.load(TruckPlacement(t.x_m, t.y_m, t.yaw_rad))
        self.site_box = to_box(scenario.site.bounds, "site")
        self.tool_change_s = scenario.tools.tool_change_s
        self.sweep_speed_m_s = scenario.tools.scanner.sweep_speed_m_s
        self.rates = {name: spec.rate_m3_s for name, spec in scenario.tools.excavators().items()}
        self.q = np.array(self.arm.q_stow, dtype=float)
        self.blend_waypoints = blend_waypoints  # passes go through their waypoints moving
        # a failed plan says where the links met soil (the rulebook's `openings.widen`): a
        # planning step of its own, costly, so only when the rules will bench for it
        self.find_grazes = find_grazes
        self.serpentine = serpentine  # dug layers alternate direction (`motion.serpentine_layers`)
        self.cut_while_moving = cut_while_moving  # a lance cuts on its way along a pass
        self.tool: ToolName | None = None
        self.tool_changes = 0
        self.free_space: list[Box] = []  # the excavated space at the last command
        self._no_fit: set[tuple[str, str, tuple[Cuboid, ...]]] = set()  # pockets too small

    def mount(self, tool: ToolName) -> tuple[float, TimedMotion | None]:
        """Change to `tool` at the rack (stowing first) if it is not mounted; time [s], motion."""
        if self.tool == tool:
            return 0.0, None
        stowing = self.stow()
        first = self.tool is None
        self.tool = tool
        if not first:
            self.tool_changes += 1  # fetching the first tool from the rack is not a change
        moving_s = stowing.duration_s if stowing is not None else 0.0
        return moving_s + self.tool_change_s, stowing

    def prepare(
        self,
        tool: ToolName,
        volume: Cuboid,
        heading: Heading,
        element_m: tuple[float, float, float],
        obstacles: Sequence[tuple[str, Cuboid, float]],
        free_space: Sequence[Cuboid],
        lean_axis: tuple[float, float, float] | None = None,
        solid: Sequence[Cuboid] = (),
    ) -> Prepared | Unworkable:
        """Passes from the tool's local planner, each timed by a checked trajectory plus cutting.

        Only plans: the arm stays where it is until `execute` or `halt_at` says what happened.
        The air knife's own local knowledge: when a horizontal lance does not fit the pocket it
        advances from (the straight lance needs its length behind the nozzle), it works the same
        face slice by slice along the heading with the lance plunged down instead.

        Args:
            tool: the mounted tool that works the command.
            volume: the command's volume in the site frame [m].
            heading: the tool's heading through it.
            element_m: the tool's gross element (x, y, depth) [m]; the scanner's is its head and
                its stand-off.
            obstacles: (name, envelope, clearance [m]) of the known objects the arm must keep
                that clearance from.
            free_space: what is excavated so far (plus the operating domain): the tool may move
                there below the ground.
            lean_axis: a fallback's tool axis, held at every target instead of the heading's,
                its cutting points unchanged (None: the heading's).
            solid: where the supervisor is sure there is no soil (the sure cores of uncovered
                objects): a lance cutting as it moves spends no cutting time there.

        Returns:
            `Prepared` (the timed passes, their recorded motions, the smallest planned clearance,
            the heading really worked and the arm's configuration at the end), or `Unworkable`
            with why not (unreachable, clearance, joint limit).
        """
        planner = local_planner(tool)
        boxes = [to_box(c, n, tol) for n, c, tol in obstacles]
        free = [to_box(c) for c in free_space]
        self.free_space = free
        pocket = (tool, heading, tuple(free_space))
        result: Prepared | Unworkable = Unworkable("clearance", "the lance does not fit here")
        if pocket not in self._no_fit:
            plans = self._down_passes(tool, volume, element_m) if heading == "down" else (
                planner.plan_passes(to_box(volume), heading, element_m))
            if lean_axis is not None:
                plans = [PassPlan(p.swept, tuple(replace(t, axis=lean_axis) for t in p.targets))
                         for p in plans]
            result = self._time_passes(tool, plans, boxes, free, heading, solid)
        lance = tool in NON_DESTRUCTIVE_EXCAVATORS  # a non-destructive lance may plunge instead
        if isinstance(result, Unworkable) and lance and heading != "down":
            self._no_fit.add(pocket)  # the same pocket will not fit the lance next time either
            plunged = [p for piece in slices(volume, heading, element_m[2])
                       for p in self._down_passes(tool, piece, element_m)]
            result = self._time_passes(tool, plunged, boxes, free, "down", solid)
        return result

    def _down_passes(self, tool: ToolName, volume: Cuboid, element_m: tuple[float, float, float],
                     ) -> list[PassPlan]:
        """The local planner's passes working `volume` down; with `serpentine`, as an operator.

        The rules' `motion.serpentine_layers`: strips along the volume's longer side (fewest
        turns), and every other layer worked backwards from where the one above ended.
        """
        planner = local_planner(tool)
        if not self.serpentine or tool == "scanner":
            return planner.plan_passes(to_box(volume), "down", element_m)
        if volume.size[1] > volume.size[0]:  # plan it with x and y exchanged, then back
            lo, hi = volume.lo, volume.hi
            swapped = Box((lo[1], lo[0], lo[2]), (hi[1], hi[0], hi[2]))
            rx, ry, rz = element_m
            plans = transposed(planner.plan_passes(swapped, "down", (ry, rx, rz)))
        else:
            plans = planner.plan_passes(to_box(volume), "down", element_m)
        return serpentine(plans)

    def execute(self, prepared: Prepared) -> None:
        """The prepared command ran to its end: the arm is where it ends."""
        self.q = np.array(prepared.q_end, dtype=float)

    def halt_at(self, prepared: Prepared, elapsed_s: float) -> np.ndarray:
        """The prepared command was stopped `elapsed_s` [s] in: the arm stays where it was then.

        Returns the arm's configuration.
        """
        self.q = prepared.pose_at(elapsed_s)
        return self.q

    def joint_move(self, q_to: np.ndarray) -> TimedMotion | None:
        """A straight joint move from the arm's configuration to `q_to`, timed like a stow.

        None when the arm is there already. Only plans: the caller says when it ran (`self.q`).
        """
        if np.allclose(self.q, q_to):
            return None
        traj = plan_segments(np.vstack([self.q, q_to]), limits_of(self.arm))
        return timed_motion(self.tool or "", traj)

    def resumed(self, back: TimedMotion | None, passes: Sequence[WorkPass],
                rest: Sequence[TimedMotion], q_start: np.ndarray, q_end: np.ndarray) -> Prepared:
        """The timeline of a command sent again: the move `back`, then its undone passes.

        `rest` are the undone passes' recorded motions; when they are not known (a run resumed
        from a state file), the arm is taken to hold at `q_start` until the command ends.
        """
        tool = self.tool or ""
        hold = TimedMotion(tool, 0.0, (0.0,), (tuple(float(v) for v in q_start),))
        motions = list(rest) if len(rest) == len(passes) else [hold] * len(passes)
        if back is not None and motions:
            motions[0] = then(back, motions[0])
        passes = [replace(p, motion=m) for p, m in zip(passes, motions, strict=True)]
        return Prepared(tuple(passes), tuple(motions), sum(p.duration_s for p in passes),
                        float("inf"), "down", np.array(q_end, dtype=float))

    def _time_passes(
        self, tool: ToolName, plans: Sequence[PassPlan], boxes: list[Box], free: list[Box],
        heading: Heading, solid: Sequence[Cuboid] = (),
    ) -> Prepared | Unworkable:
        passes: list[WorkPass] = []
        motions: list[TimedMotion] = []
        q = self.q
        min_clear = float("inf")
        total = 0.0
        for k, plan in enumerate(plans):
            before = plans[k - 1].swept if k else None
            swept = to_cuboid(plan.swept)  # once: the cut, the scan's time and the record
            planned = self._plan_pass(tool, q, plan, swept, boxes, free, before, solid)
            if isinstance(planned, MotionFailure):
                find = (partial(self._grazes, tool, planned, q, plans[k:], boxes, free)
                        if self.find_grazes else None)
                return Unworkable(planned.reason, planned.message, find)
            result, duration = planned
            motion = timed_motion(tool, result.trajectory)
            passes.append(WorkPass(swept, duration, motion))
            motions.append(motion)
            min_clear = min(min_clear, result.min_clearance_m)
            total += duration
            q = result.q_end
        return Prepared(tuple(passes), tuple(motions), total, min_clear, heading, q)

    def _plan_pass(self, tool: ToolName, q: np.ndarray, plan: PassPlan, swept: Cuboid,
                   boxes: list[Box], free: list[Box], before: Box | None,
                   solid: Sequence[Cuboid]) -> tuple[MotionPlan, float] | MotionFailure:
        """One pass's checked motion and how long the pass takes [s].

        A lance that cuts as it moves and steps in from the pass beside it is as quick stopping
        at every waypoint as blending through them when its cut outlasts even the stopping
        motion: then the blend is not planned (it was most of a keyhole plan's cost).
        """
        lance_moving = self.cut_while_moving and tool in NON_DESTRUCTIVE_EXCAVATORS
        beside = before is not None and touching(before, plan.swept)
        cut_s = self._cut_s(tool, swept, solid)
        result = plan_motion(
            self.arm, tool, q, plan.targets, boxes, [*free, plan.swept], self.site_box,
            blend=self.blend_waypoints,
            stop_within_s=cut_s + 1e-9 if lance_moving and beside else None)
        if isinstance(result, MotionFailure):
            return result
        return result, self._pass_s(tool, plan, swept, result.trajectory, beside, cut_s)

    def _cut_s(self, tool: ToolName, swept: Cuboid, solid: Sequence[Cuboid] = ()) -> float:
        """How long the tool cuts a pass's soil at its rate [s] (0: no rate).

        The soil is the swept volume, less what is sure to be no soil when a lance cuts as it
        moves (it blows past a pipe it has uncovered; a placed tool cuts its whole element).
        """
        rate = self.rates.get(tool)
        if not rate:
            return 0.0
        soil_m3 = swept.volume
        if solid and self.cut_while_moving and tool in NON_DESTRUCTIVE_EXCAVATORS:
            soil_m3 -= sum(o.volume for c in solid if (o := swept.intersection(c)) is not None)
        return max(soil_m3, 0.0) / rate

    def _pass_s(self, tool: ToolName, plan: PassPlan, swept: Cuboid,
                trajectory: JointTrajectory, beside: bool, cut_s: float) -> float:
        """How long a pass takes [s]: its motion and its tool's work (the scan's, or the cut's).

        `beside`: the pass before ends beside this one; `cut_s`: its cut (`_cut_s`).
        """
        if tool == "scanner":  # the sensors read while the head sweeps its lane slowly
            return max(trajectory.duration_s, max(swept.size[:2]) / self.sweep_speed_m_s)
        if not (self.cut_while_moving and tool in NON_DESTRUCTIVE_EXCAVATORS):
            return trajectory.duration_s + cut_s  # the arm places the tool, then it cuts
        # A lance blows as the arm carries it: along its pass from the first target on, and on
        # its way from the pass before when that one ends beside it and the way is one straight
        # leg (the nozzle steps into the next strip's soil; a detour lifts it out).
        n = len(plan.targets)
        stepping = beside and len(trajectory.waypoints) == n + 1
        moving_s = trajectory.duration_s if stepping else traverse_s(trajectory, n)
        return trajectory.duration_s + cut_s - min(cut_s, moving_s)

    def _grazes(self, tool: ToolName, failure: MotionFailure, q: np.ndarray,
                plans: Sequence[PassPlan], boxes: list[Box], free: list[Box],
                ) -> tuple[Graze, ...]:
        """Where the passes from one that broke the soil rule take the links through soil.

        The failed pass and the command's last are planned again with the links free to pass
        through soil, as if every pass between were dug; their paths, or else the leg that
        broke the rule, are swept (`robot.graze`). () for any rule but the soil's.
        """
        if failure.pair is None or failure.pair[1] != "soil" or failure.leg is None:
            return ()
        path: list[np.ndarray] = []
        done = [*free, *(p.swept for p in plans)]
        # the failed pass and the command's last (deepest): the links' soil between the two
        # lies within the boxes of theirs on each side of the opening
        for plan in (plans[0], plans[-1]) if len(plans) > 1 else plans[:1]:
            relaxed = plan_motion(self.arm, tool, q, plan.targets, boxes, done, self.site_box,
                                  soil_slack_m=GRAZE_SLACK_M)
            if not isinstance(relaxed, MotionPlan):
                break
            path += list(relaxed.trajectory.waypoints)
            q = relaxed.q_end
        if not path:
            path = [np.array(failure.leg[0]), np.array(failure.leg[1])]
        around = plans[0].swept
        return swept_grazes(self.arm, tool, path, done, self.site_box, around,
                            (*GRAZING_LINKS, tool))  # the tool's shank, too

    def move_base(self, placement: TruckPlacement) -> None:
        """Re-park (issue 24): the arm's model follows its base to `placement`, stowed there."""
        self.arm = RexArm.load(placement)
        self.q = np.array(self.arm.q_stow, dtype=float)
        self._no_fit.clear()  # pockets too small from the old place may fit from the new one

    def stow(self) -> TimedMotion | None:
        """Lift the tool straight out to above the ground, then go to the stowed configuration."""
        if np.allclose(self.q, self.arm.q_stow):
            return None
        tool = self.tool or "primary"
        p = self.arm.tool_position(self.q, tool)
        axis = self.arm.tool_axis(self.q, tool)
        lift = ToolTarget((float(p[0]), float(p[1]), max(float(p[2]), STOW_LIFT_Z_M)),
                          (float(axis[0]), float(axis[1]), float(axis[2])))
        free = [*self.free_space, to_box(Cuboid(
            (float(p[0]) - 0.5, float(p[1]) - 0.5, float(p[2]) - 0.2),
            # up to above the lift, or the tool itself when a halt finds it higher already
            (float(p[0]) + 0.5, float(p[1]) + 0.5, max(STOW_LIFT_Z_M, float(p[2])) + 1.0)))]
        lifted = plan_motion(self.arm, tool, self.q, [lift], [], free, self.site_box)
        waypoints = [self.q]
        if isinstance(lifted, MotionPlan):
            waypoints.append(lifted.q_end)  # else: already clear of the soil, go straight
        waypoints.append(np.array(self.arm.q_stow, dtype=float))
        traj = plan_segments(np.vstack(waypoints), limits_of(self.arm))
        self.q = np.array(self.arm.q_stow, dtype=float)  # the stow is always run at once
        return timed_motion(tool, traj)
