"""The tool registry: one row per tool, and every list of tools derived from it."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from typing import get_args

import pytest

from rex_bt.interface import DESTRUCTIVE_TOOLS, FAULT_OF_TOOL
from rex_bt.sim.soil import TOOL_CODES
from rex_bt.viz.plot import TOOL_COLOURS, tool_rows
from rex_bt.vocabulary import TOOL_OF
from rex_bt.world.scenario import FAULT_KINDS
from rex_bt.world.scenario_tools import TOOLS_KEYS
from robot.errors import UnknownTool
from robot.model import TOOL_LINKS, TOOL_NAMES, URDF_PATH
from robot.tools.planners import local_planner
from robot.tools.registry import (
    EXCAVATORS,
    TOOLS,
    ToolName,
    label_of,
    tool_spec,
)


def test_tool_name_names_exactly_the_registered_tools() -> None:
    """The `ToolName` Literal the type checker sees holds the registry's keys, no more."""
    assert set(get_args(ToolName)) == set(TOOLS)
    assert all(spec.name == name for name, spec in TOOLS.items())


def test_every_list_of_tools_derives_from_the_registry() -> None:
    """Links, faults, destructive tools, soil codes, plot colours and world keys follow TOOLS."""
    assert set(TOOL_NAMES) == set(TOOL_LINKS) == set(FAULT_OF_TOOL) == set(TOOLS)
    assert {n for n, s in TOOLS.items() if s.destructive} == DESTRUCTIVE_TOOLS
    assert list(TOOL_CODES) == list(EXCAVATORS) and sorted(TOOL_CODES.values()) == list(
        range(1, len(EXCAVATORS) + 1))
    assert set(TOOL_COLOURS) == set(TOOLS)
    assert set(FAULT_OF_TOOL.values()) <= set(FAULT_KINDS)
    assert set(EXCAVATORS) <= set(TOOLS_KEYS) and set(TOOL_OF.values()) <= set(TOOLS)


def test_every_tool_has_its_links_in_the_urdf() -> None:
    """Each registered shank and cutter link, and each tool's frame, is in the shipped URDF."""
    links = {e.get("name") for e in ET.parse(URDF_PATH).getroot().iter("link")}
    for name, spec in TOOLS.items():
        assert set(spec.shank_links + spec.cutter_links) <= links, name
        assert f"{name}_tcp" in links


@pytest.mark.parametrize("name", sorted(TOOLS))
def test_every_tool_has_a_local_planner(name: str) -> None:
    """The module each row names is importable and offers `plan_passes`."""
    assert callable(local_planner(name).plan_passes)


def test_an_excavator_has_defaults_and_the_scanner_none() -> None:
    """Excavating tools carry a world file's defaults with a positive rate; the scanner none."""
    assert TOOLS["scanner"].excavator is None
    for name in EXCAVATORS:
        defaults = TOOLS[name].excavator
        assert defaults is not None and defaults.rate_m3_s > 0 and min(defaults.reach_m) > 0


def test_an_unknown_tool_is_refused_listing_the_tools() -> None:
    """tool_spec names the tools it knows; label_of leaves an unknown name as it is."""
    with pytest.raises(UnknownTool, match="no tool 'drill'; choose one of: scanner, primary"):
        tool_spec("drill")
    assert label_of("primary") == "auger" and label_of("drill") == "drill"


def test_the_plot_shows_an_optional_tool_only_when_it_worked() -> None:
    """The timeline's rows are the fitted tools, plus any other registered tool with spans."""
    fitted = tuple(n for n, s in TOOLS.items() if s.fitted)
    assert tool_rows([("primary", 0.0, 1.0)]) == fitted
    assert tool_rows([("drill", 0.0, 1.0)]) == fitted  # not registered: no row
