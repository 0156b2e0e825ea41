"""A world file's `tools:` section: the registry's excavators, an optional one only if named."""

from __future__ import annotations

import pytest
import yaml

from rex_bt.errors import WorldFileError
from rex_bt.run.state_world import scenario_document
from rex_bt.world.scenario import load_scenario, load_scenario_text
from rex_bt.world.scenario_tools import default_excavator

WORLD = """
name: w
units: ft
site: {length_x: 5, width_y: 5, depth: 5}
objects:
  - {name: pipe, role: target, material: steel,
     two_point: {from: [0, 2.5, 3.5], to: [5, 2.5, 3.5], section: [4 in, 4 in]}}
"""


def test_a_world_without_the_vacuum_carries_the_papers_tools() -> None:
    """The paper's example has no vacuum: primary and secondary only, nothing more."""
    tools = load_scenario("worlds/paper_example.yaml").tools
    assert tools.more == () and list(tools.excavators()) == ["primary", "secondary"]
    assert tools.excavator("vacuum") is None


def test_a_named_vacuum_gets_the_registrys_figures_or_the_files() -> None:
    """`vacuum: {}` fits the registry's vacuum; a key it gives wins over the registry's."""
    fitted = load_scenario_text(WORLD + "tools: {vacuum: {}}\n", "w.yaml").tools
    assert fitted.more == (("vacuum", default_excavator("vacuum")),)
    faster = load_scenario_text(WORLD + "tools: {vacuum: {rate: 0.001 m3/s}}\n", "w.yaml")
    spec = faster.tools.excavator("vacuum")
    assert spec is not None and spec.rate_m3_s == 0.001 and spec.kind == "vacuum"


def test_an_unknown_tool_is_refused_naming_the_tools() -> None:
    """A tool the registry does not know is one error line that lists the keys `tools:` takes."""
    with pytest.raises(WorldFileError, match=r"tools.*vacuum") as err:
        load_scenario_text(WORLD + "tools: {drill: {}}\n", "w.yaml")
    assert "\n" not in str(err.value)


def test_a_vacuum_fault_is_a_fault_kind() -> None:
    """The registry's fault kind of the vacuum is accepted in `faults:`."""
    text = WORLD + "tools: {vacuum: {}}\nfaults: [vacuum_fault@10s-20s]\n"
    assert load_scenario_text(text, "w.yaml").faults[0].kind == "vacuum_fault"


def test_a_saved_world_writes_its_vacuum_back() -> None:
    """The state file's world document keeps the vacuum and reads back to the same tools."""
    scenario = load_scenario("worlds/vacuum_keyhole.yaml")
    doc = scenario_document(scenario)
    assert "vacuum" in doc["tools"]
    again = load_scenario_text(yaml.safe_dump(doc), "again.yaml")
    assert again.tools == scenario.tools


@pytest.mark.parametrize(("extra", "may_miss"), [
    ("", False),
    ("ground: {sensing: realistic}\n", True),
    ("tools: {scanner: {may_miss: true}}\n", True),
    ("ground: {sensing: realistic}\ntools: {scanner: {may_miss: false}}\n", False),
])
def test_the_data_sheet_says_whether_the_scanner_may_miss(extra: str, may_miss: bool) -> None:
    """The supervisor's belief in misses is the scanner's data sheet; unstated, the ground's."""
    assert load_scenario_text(WORLD + extra, "w.yaml").spec.sensors_may_miss is may_miss


def test_a_may_miss_that_is_no_boolean_is_refused() -> None:
    """`may_miss: sometimes` is one error line naming the field."""
    with pytest.raises(WorldFileError, match=r"tools.scanner.may_miss") as err:
        load_scenario_text(WORLD + "tools: {scanner: {may_miss: sometimes}}\n", "w.yaml")
    assert "\n" not in str(err.value)
