"""The per-site strike-risk budget (issue 29) as Operate applies it, piece by piece.

A destructive command whose predicted strike risk would take the run's over the rulebook's
`risk.max_strike_probability` goes to the non-destructive tool, once that tool is known to be
able to work it (a tool change to a tool that cannot costs two changes).
The listing says each of these.
"""

from __future__ import annotations

import numpy as np

from rex_bt.behaviours.activities import Activity
from rex_bt.behaviours.context import RunContext
from rex_bt.interface import DESTRUCTIVE_TOOLS, ToolName
from rex_bt.knowledge.decisions import Decision
from rex_bt.knowledge.risk import chance
from rex_bt.machine import Prepared, Unworkable
from rex_bt.strategies import Piece
from rex_bt.vocabulary import ActivityName, tool_of
from rex_bt.world.geometry import Cuboid
from robot.tools.registry import label_of

RULE = "risk::budget"


def safe_tool(ctx: RunContext) -> ToolName:
    """The tool a command over the risk budget goes to: the rulebook's non-destructive one.

    Args:
        ctx: the run's context (its rulebook and the tools its truck carries).

    Returns:
        `keyhole.non_destructive_tool` when the truck carries it, else the air knife.
    """
    return tool_of("secondary", ctx.knowledge.rules.keyhole.non_destructive_tool,
                   ctx.scenario.tools.excavators())


def _known_and_dug(ctx: RunContext) -> tuple[list[Cuboid], list[Cuboid]]:
    """What the risk model excludes: the known objects, and what is dug or already charged."""
    assert ctx.risk is not None
    model = ctx.model
    return ([o.bounds for o in model.objects.values()],
            [*model.working_regions(), *ctx.risk.charged])


def over_budget(ctx: RunContext, planned: ToolName, piece: Piece) -> tuple[float, float] | None:
    """(predicted, budget) when `planned` working `piece` would take the risk over the budget."""
    budget = ctx.knowledge.rules.risk.max_strike_probability
    if planned not in DESTRUCTIVE_TOOLS or ctx.risk is None or budget >= 1.0:
        return None
    known, dug = _known_and_dug(ctx)
    rate = ctx.risk.command_rate(piece.volume, known, dug, list(ctx.model.looks))
    predicted = chance(ctx.risk.rate + rate)
    return (predicted, budget) if predicted > budget else None


def prepare_after_change(ctx: RunContext, rules: Activity, piece: Piece,
                         decision: Decision) -> Prepared | Unworkable:
    """The non-destructive tool's plan for `piece` as it would start: stowed, after the change.

    Only plans: the arm's configuration and the machine's free space are left as they were.
    """
    machine = ctx.machine
    q, free = machine.q, machine.free_space
    machine.q = np.array(machine.arm.q_stow, dtype=float)
    try:
        return rules.prepare(ctx, safe_tool(ctx), piece, decision)
    finally:
        machine.q, machine.free_space = q, free


def refused_by(ctx: RunContext, activity: ActivityName, tool: ToolName, piece: Piece,
               decision: Decision, rules: Activity, over: tuple[float, float]) -> str | None:
    """Why the non-destructive tool cannot take `piece` over from `tool` (None: it can)."""
    prepared = prepare_after_change(ctx, rules, piece, decision)
    if isinstance(prepared, Unworkable):
        return (f"{safe_tool(ctx)} cannot work the {decision.region} ({prepared.reason}), "
                f"which the risk budget gives it: {prepared.message}")
    predicted, budget = over
    ctx.add_step(activity, decision.region,
                 f"the {tool} here would take the predicted strike risk to "
                 f"{100 * predicted:.1f} %, over the budget of {100 * budget:g} % "
                 f"(risk.max_strike_probability): the {label_of(safe_tool(ctx))} works it, and "
                 f"what follows it until the {label_of(tool)} fits the budget", RULE)
    return None
