"""One object per working activity: the leaves are generic and the commands are the record's."""

from __future__ import annotations

import ast
import json
from pathlib import Path

import pytest

from rex_bt.behaviours.activities import ACTIVITIES, element_for, element_of
from rex_bt.knowledge.decisions import Decision
from rex_bt.record.events import EventBus
from rex_bt.run.build import build_context
from rex_bt.run.config import RunConfig
from rex_bt.vocabulary import TOOL_OF
from rex_bt.world.geometry import Cuboid
from tests.safety_fixtures import paper, run_with

ROOT = Path(__file__).resolve().parent.parent
GOLDEN = Path(__file__).with_name("golden") / "paper1985_commands.json"
GENERIC_LEAVES = ("plan.py", "operate.py", "evaluate.py", "fallback.py")


def test_each_working_activity_has_its_object_and_tool() -> None:
    """scan, primary and secondary each map to an object of that name planning its own tool."""
    assert sorted(ACTIVITIES) == ["primary", "scan", "secondary"]
    for name, work in ACTIVITIES.items():
        assert work.name == name and work.default_tool == TOOL_OF[name]


@pytest.mark.parametrize("leaf", GENERIC_LEAVES)
def test_the_leaves_never_switch_on_the_activity_name(leaf: str) -> None:
    """No comparison in a generic leaf tests `activity` against a name: the objects differ."""
    tree = ast.parse((ROOT / "rex_bt" / "behaviours" / leaf).read_text())
    names = {"scan", "primary", "secondary"}
    for node in ast.walk(tree):
        if not isinstance(node, ast.Compare):
            continue
        sides = [node.left, *node.comparators]
        subject = any(isinstance(s, ast.Attribute) and s.attr == "activity" for s in sides)
        constant = any(isinstance(s, ast.Constant) and s.value in names for s in sides)
        assert not (subject and constant), f"{leaf}:{node.lineno} switches on the activity"


def test_only_the_primary_keeps_tolerance_zones() -> None:
    """The primary's commands keep out of every known object's zone; scan and secondary none."""
    ctx, _ = build_context(paper(), RunConfig(), EventBus())
    from rex_bt.world_model.preplan import from_preplan

    ctx.model = from_preplan(ctx.scenario, ctx.knowledge.rules.map.search_m)
    width = ctx.knowledge.rules.tolerance_zone.width_m
    assert ACTIVITIES["primary"].zones(ctx) == {n: width for n in ctx.model.objects}
    assert ctx.model.objects and not ACTIVITIES["scan"].zones(ctx)
    assert not ACTIVITIES["secondary"].zones(ctx)


def test_the_plunged_lance_works_half_the_element_depth() -> None:
    """A `secondary_lance` decision thins the air knife's element; any other keeps the tool's."""
    tools = paper().spec.tools
    box = Cuboid((0.0, 0.0, -1.0), (1.0, 1.0, 0.0))
    plain = Decision("secondary", "r", "sec_plan::x", "why", box)
    lance = Decision("secondary", "r", "fallback::secondary_lance", "why", box)
    x, y, z = element_of(tools, "secondary")
    assert element_for(tools, "secondary", plain) == (x, y, z)
    assert element_for(tools, "secondary", lance) == (x, y, z / 2)
    assert element_of(tools, "scanner")[:2] == (tools.scanner.head_x_m, tools.scanner.head_y_m)


@pytest.mark.parametrize("strategy", ["volume"])
def test_the_activities_send_the_kept_record_of_commands(strategy: str) -> None:
    """The paper run's commands (tool, heading, volume, passes, time) are the kept record.

    `tests/golden/paper1985_commands.json` was written from the code before the activity objects.
    """
    _, rec = run_with([], RunConfig(strategy=strategy))
    got = [{"t_s": round(e.t_s, 6), **e.data} for e in rec.of("command")]
    assert got == json.loads(GOLDEN.read_text())[strategy]


def test_the_auger_works_a_slice_that_ends_on_a_tolerance_zone_face() -> None:
    """modern_18in's top slice ends on found_1's 18 in zone: the auger works it, no fallback."""
    from rex_bt.run.runner import run_scenario

    result = run_scenario(paper(), RunConfig(rules="modern_18in"))
    rules = [s.rule for s in result.steps]
    assert result.outcome == "exposed" and result.stats.strikes == 0
    assert not any(r.startswith("fallback::primary") for r in rules), rules
    assert result.stats.primary_pct > 0.0
