"""Tick a REX tree by hand and record what it does, tick by tick."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import py_trees

from rex_bt.behaviours.context import RunContext
from rex_bt.record.events import EventBus
from rex_bt.run.build import build_context
from rex_bt.run.config import RunConfig
from rex_bt.run.trees import create_rex_tree
from rex_bt.world.scenario import load_scenario_text

WORLDS = Path(__file__).resolve().parent.parent / "worlds"


@dataclass
class Ticked:
    """The tip after each tick where it changed, and the clock after every tick."""

    ctx: RunContext
    tips: list[tuple[int, str]] = field(default_factory=list)
    clock_s: list[float] = field(default_factory=list)


def tick_world(text: str, strategy: str = "volume", max_ticks: int = 20_000) -> Ticked:
    """Build a run from world text and tick it to its stop step."""
    scenario = load_scenario_text(text, "test.yaml")
    ctx, _ = build_context(scenario, RunConfig(strategy=strategy), EventBus())
    root = create_rex_tree()
    tree = py_trees.trees.BehaviourTree(root)
    tree.setup(context=ctx)
    out = Ticked(ctx)
    for tick in range(max_ticks):
        tree.tick()
        out.clock_s.append(ctx.clock_s)
        tip = root.tip()
        name = tip.name if tip is not None else ""
        if not out.tips or out.tips[-1][1] != name:
            out.tips.append((tick, name))
        if ctx.steps and ctx.steps[-1].activity == "stop":
            return out
    raise AssertionError(f"no stop within {max_ticks} ticks")


@dataclass
class Statuses:
    """The watched nodes' statuses at each tick where any of them changed."""

    ctx: RunContext
    changes: list[tuple[int, tuple[str, ...]]] = field(default_factory=list)


def tick_statuses(text: str, watch: tuple[str, ...], until_steps: int,
                  strategy: str = "volume", max_ticks: int = 20_000) -> Statuses:
    """Tick a run until its listing has `until_steps` steps, recording the `watch`ed nodes."""
    scenario = load_scenario_text(text, "test.yaml")
    ctx, _ = build_context(scenario, RunConfig(strategy=strategy), EventBus())
    root = create_rex_tree()
    tree = py_trees.trees.BehaviourTree(root)
    tree.setup(context=ctx)
    nodes = {n.name: n for n in root.iterate()}
    out = Statuses(ctx)
    for tick in range(max_ticks):
        tree.tick()
        row = tuple(nodes[name].status.name for name in watch)
        if not out.changes or out.changes[-1][1] != row:
            out.changes.append((tick, row))
        if len(ctx.steps) >= until_steps:
            return out
    raise AssertionError(f"fewer than {until_steps} steps within {max_ticks} ticks")
