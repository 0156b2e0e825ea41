"""The re-park fallback (issue 24): stow, move the truck, re-register the site, go on.

The last alternative before `unreachable`, in the trees of a world whose truck is movable. The
reach map ranks places in the truck's region (`robot.parking`); the first place from which a
plan of the episode works (every command of it plans from there, or fails only where a link
grazes the hole and the rulebook's benching has a bench for it) is where the truck goes.
The ground is told (`Ground.move_base`), the machine's arm model follows its base, the spec's
truck is the new place, and the plan is left for the operate leaf, as an alternative's is.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import replace
from typing import ClassVar

import numpy as np
from py_trees.common import Access, Status

from rex_bt.behaviours.activities import ACTIVITIES
from rex_bt.behaviours.base import RexBehaviour
from rex_bt.behaviours.benching import Benches
from rex_bt.behaviours.context import RunContext
from rex_bt.knowledge.decisions import Decision
from rex_bt.knowledge.fallbacks import Attempt
from rex_bt.knowledge.repark import (
    MAX_MOVES,
    REPARK_RULE,
    repark_origin,
    repark_plans,
    repark_reason,
)
from rex_bt.machine import Unworkable, to_box
from rex_bt.record.event_kinds import TruckMoveEvent
from rex_bt.strategies import Piece
from rex_bt.vocabulary import ActivityName
from rex_bt.world.input_limits import truck_clear_of_site
from rex_bt.world.scenario_types import Truck
from rex_bt.world_model.objects import Domain
from robot.model import RexArm, TruckPlacement
from robot.parking import places_in, rank_places
from robot.tools.registry import label_of

MAX_PLACES_PLANNED = 6  # places tried by planning, best of the reach map first


class MoveTruck(RexBehaviour):
    """Re-park the truck where a failed plan works, then hand that plan to the operate leaf.

    FAILURE when the truck may not move, has moved `MAX_MOVES` times, or no place of its
    region serves the plan; RUNNING while the stow and the move take their time; SUCCESS with
    the plan's commands on the blackboard.
    """

    BLACKBOARD: ClassVar[dict[str, Access]] = {
        "attempts": Access.READ, "alternatives": Access.WRITE, "decision": Access.WRITE,
        "pieces": Access.WRITE}

    def __init__(self, activity: ActivityName) -> None:
        super().__init__(f"Move the truck for the {activity}")
        self.activity = activity
        self._left_s = 0.0  # the move's time still to spend [s]
        self._ready: list[Piece] | None = None  # the plan's commands, once parked

    def initialise(self) -> None:
        """A new try: nothing under way."""
        self._left_s, self._ready = 0.0, None

    def update(self) -> Status:
        """Find the place and start the move, or spend its time; SUCCESS once parked."""
        ctx = self.ctx
        if self._ready is None:
            started = self._start(ctx)
            if started is not None:
                self.feedback_message = started
                return Status.FAILURE
        dt = min(ctx.max_tick_s, self._left_s)
        if dt > 0:
            ctx.spend(dt)
            self._left_s -= dt
        if self._left_s > 1e-9:
            self.feedback_message = f"moving the truck: {self._left_s:.0f} s to go"
            return Status.RUNNING
        pieces = self._ready or []
        self.board.pieces = pieces
        self.feedback_message = f"{REPARK_RULE}: {len(pieces)} command(s)"
        return Status.SUCCESS

    def _start(self, ctx: RunContext) -> str | None:
        """Choose the place and move there; why not (None: the move is under way)."""
        assert self.blackboard is not None
        truck = ctx.scenario.truck
        if not truck.movable:
            return "the truck may not move"
        if ctx.truck_moves >= MAX_MOVES:
            return f"the truck has moved {MAX_MOVES} times"
        attempts: tuple[Attempt, ...] = self.blackboard.attempts
        origin = repark_origin(attempts, self.activity)
        if origin is None:
            return "no plan to work from elsewhere"
        found = self._place_for(ctx, origin, repark_plans(attempts, self.activity))
        if found is None:
            return "no place in the truck's region serves the work"
        place, decision, pieces, drive_m = found
        work = ACTIVITIES[self.activity]
        reason = repark_reason(label_of(work.tool(ctx)), origin.failure,
                               (place.x_m, place.y_m), math.degrees(place.yaw_rad), drive_m,
                               truck.move_time_s)
        self._move(ctx, place, reason)
        self.blackboard.alternatives = (*self.blackboard.alternatives, decision)
        self.board.decision = decision
        assert decision.domain is not None
        ctx.publish_changes([ctx.model.activate(Domain(
            decision.region, self.activity, decision.domain, decision.heading, "active",
            decision.rule))])
        ctx.add_step(self.activity, decision.region, reason, REPARK_RULE)
        self._ready = pieces
        return None

    def _move(self, ctx: RunContext, place: TruckPlacement, reason: str) -> None:
        """Stow, tell the ground, move the arm's base; the time is spent tick by tick."""
        truck = ctx.scenario.truck
        stowing = ctx.machine.stow()
        stow_s = stowing.duration_s if stowing is not None else 0.0
        if stowing is not None:
            ctx.publish_motion(stowing)
        ctx.link.move_base(place.x_m, place.y_m, place.yaw_rad)
        ctx.machine.move_base(place)
        # the site re-registered from the new place: every frame the leaves read follows it
        ctx.scenario = replace(ctx.scenario, truck=replace(
            truck, x_m=place.x_m, y_m=place.y_m, yaw_rad=place.yaw_rad))
        ctx.truck_moves += 1
        self._left_s = stow_s + truck.move_time_s
        ctx.bus.publish(TruckMoveEvent(
            (round(truck.x_m, 4), round(truck.y_m, 4), round(truck.yaw_rad, 6)),
            (round(place.x_m, 4), round(place.y_m, 4), round(place.yaw_rad, 6)),
            round(self._left_s, 3), reason))

    def _place_for(self, ctx: RunContext, origin: Attempt, plans: list[Decision],
                   ) -> tuple[TruckPlacement, Decision, list[Piece], float] | None:
        """The best place of the reach map from which one of `plans` works whole."""
        work = ACTIVITIES[self.activity]
        what = origin.decision.region if origin.decision is not None else "work"
        reach = work.work_to_reach(ctx, origin.undone, what)
        if reach is None or not plans:
            return None
        boxes = [to_box(b) for b in reach[0]]
        truck, spec = ctx.scenario.truck, ctx.scenario
        now = TruckPlacement(truck.x_m, truck.y_m, truck.yaw_rad)
        centre = np.mean([b.center for b in reach[0]], axis=0)
        places = [p for p in places_in(truck.park_regions, now, (centre[0], centre[1]))
                  if truck_clear_of_site(spec.site, spec.tools,
                                         Truck(p.x_m, p.y_m, p.yaw_rad))]
        tool = work.tool(ctx)
        heading = origin.decision.heading if origin.decision is not None else "down"
        ranked = rank_places(RexArm.load, places, now, boxes, tool, heading)
        cut = [(d, work.pieces(ctx, d)) for d in plans]
        for place in ranked[:MAX_PLACES_PLANNED]:
            for decision, pieces in cut:  # the plan the rules made first, then the others
                if pieces and self._works_from(ctx, place.placement, decision, pieces) < 2:
                    return place.placement, decision, pieces, place.drive_m
        return None

    def _works_from(self, ctx: RunContext, place: TruckPlacement, decision: Decision,
                    pieces: list[Piece]) -> int:
        """How `decision` plans from `place`, the arm there stowed: 0 whole, 1 once benched, 2 not.

        Benched: every command that does not plan fails only where a link grazes the hole, and
        the rulebook's benching has a bench for each graze (the operate leaf will cut them).
        """
        work = ACTIVITIES[self.activity]
        tool = work.tool(ctx)
        tier = 0
        with _arm_at(ctx, place):
            for piece in pieces:
                prepared = work.prepare(ctx, tool, piece, decision)
                if not isinstance(prepared, Unworkable):
                    continue
                if not Benches.would_make_room(ctx, decision, piece, prepared, tool):
                    return 2
                tier = 1
        return tier


@contextmanager
def _arm_at(ctx: RunContext, place: TruckPlacement) -> Iterator[None]:
    """The machine's arm at `place`, stowed, for planning only; put back after."""
    machine, spec = ctx.machine, ctx.scenario
    arm, q = machine.arm, machine.q.copy()
    machine.arm = RexArm.load(place)
    machine.q = np.array(machine.arm.q_stow, dtype=float)
    ctx.scenario = replace(spec, truck=replace(spec.truck, x_m=place.x_m, y_m=place.y_m,
                                               yaw_rad=place.yaw_rad))
    try:
        yield
    finally:
        machine.arm, machine.q, ctx.scenario = arm, q, spec
