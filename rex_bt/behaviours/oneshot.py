"""The one-shot activities: start, preplan, stop."""

from __future__ import annotations

from typing import ClassVar

from py_trees.common import Access, Status

from rex_bt.behaviours.base import RexBehaviour
from rex_bt.record.event_kinds import OutcomeEvent, WorldModelEvent
from rex_bt.world_model.preplan import from_preplan


class Start(RexBehaviour):
    """Step 1: initialise the control structure."""

    BLACKBOARD: ClassVar[dict[str, Access]] = {"path": Access.WRITE}

    def __init__(self) -> None:
        super().__init__("Start")

    def update(self) -> Status:
        """Welcome, and enable the path to preplan."""
        ctx = self.ctx
        ctx.add_step("start", "site", "initialise the control structure", "start::init")
        self.enable("preplan")
        return Status.SUCCESS


class Preplan(RexBehaviour):
    """Step 2: enter the utility map into the world model; the only path out is scan."""

    BLACKBOARD: ClassVar[dict[str, Access]] = {"path": Access.WRITE}

    def __init__(self) -> None:
        super().__init__("Preplan")

    def update(self) -> Status:
        """Build the world model from the map (inflated by its uncertainty), never the truth."""
        ctx = self.ctx
        rules = ctx.knowledge.rules
        ctx.model = from_preplan(
            ctx.scenario, rules.map.search_m, rules.identity.min_confidence,
            max(rules.map.search_m, rules.identity.search_band_m) if rules.identity.search
            else 0.0)
        names = sorted(ctx.model.objects)
        ctx.add_step(
            "preplan",
            "site",
            "obtain the target object as it was preplanned "
            f"({', '.join(names) or 'no map objects'})",
            "preplan::map",
        )
        for obj in ctx.model.objects.values():
            ctx.bus.publish(WorldModelEvent.of("object_added", obj.name, obj.summary()))
        transition = ctx.knowledge.after_preplan()
        self.enable(transition.path)
        return Status.SUCCESS


class StopActivity(RexBehaviour):
    """The last step: stow the arm and end the run with the outcome the evaluation chose."""

    BLACKBOARD: ClassVar[dict[str, Access]] = {"decision": Access.WRITE}

    def __init__(self) -> None:
        super().__init__("Stop")

    def update(self) -> Status:
        """Stow (timed), then record the outcome."""
        ctx = self.ctx
        motion = ctx.machine.stow()
        if motion is not None:
            ctx.move_arm(motion)
            ctx.spend(motion.duration_s)
        self.board.decision = None
        ctx.add_step("stop", "site", ctx.reason, "stop::" + (ctx.outcome or "stop"))
        ctx.bus.publish(OutcomeEvent(ctx.outcome, ctx.reason))
        return Status.SUCCESS
