"""Rulebooks: every threshold read in the file's unit, and each bad field refused by name."""

from __future__ import annotations

import ast
import re
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path
from typing import Any

import pytest
import yaml

from rex_bt.errors import RulebookError
from rex_bt.knowledge.rulebook import SHIPPED, Rulebook, load_rulebook, parse_rulebook
from rex_bt.world.units import IN_M


def _paper_doc() -> dict[str, Any]:
    from importlib import resources

    text = resources.files("rex_bt.knowledge").joinpath("paper1985.yaml").read_text()
    doc = yaml.safe_load(text)
    assert isinstance(doc, dict)
    return doc


def _parse(doc: dict[str, Any]) -> Rulebook:
    return parse_rulebook(yaml.safe_dump(doc), "rules.yaml")


def test_paper1985_thresholds_in_metres() -> None:
    """The paper's rulebook gives 18, 6, 36, 6, 4, 2, 2, 2 and 4 in, and no zone."""
    r = load_rulebook()
    assert r.name == "paper1985" and r.source == "paper1985"
    assert (r.scan.scans_before_top_slice, r.scan.rescan_after_top_slice) == (2, True)
    inches = [r.top_slice.min_depth_m, r.top_slice.tolerance_m, r.top_slice.max_depth_m,
              r.corners.clearance_m, r.corners.below_target_m, r.corners.wall_margin_m,
              r.middle.clearance_m, r.secondary.beyond_target_m, r.secondary.merge_distance_m,
              r.tolerance_zone.width_m]
    assert [round(v / IN_M, 9) for v in inches] == [18, 6, 36, 6, 4, 2, 2, 2, 4, 0]
    assert r.corners.order == ("origin", "along_target") and r.secondary.trench_uncovered is False
    assert (r.health.gas_alarm_ppm, r.health.on_scanner_sensor_fault, r.health.on_scanner_fault,
            r.health.on_primary_fault, r.health.on_secondary_fault) == (
                1000.0, "continue", "stop", "secondary", "stop")


def test_every_shipped_rulebook_loads_by_name() -> None:
    """Each shipped rulebook loads by its name and says so; the zone differs where it should."""
    zones = {name: load_rulebook(name).tolerance_zone.width_m for name in SHIPPED}
    assert all(load_rulebook(name).name == name for name in SHIPPED)
    assert zones["paper1985"] == 0.0 and zones["modern_18in"] == pytest.approx(18 * IN_M)


def test_units_and_optional_health_are_read_from_the_file() -> None:
    """`units: m` makes bare numbers metres; health settings override the defaults."""
    doc = _paper_doc()
    doc["units"] = "m"
    doc["health"] = {"gas_alarm_ppm": 500, "primary": "stop"}
    doc.pop("name")
    r = _parse(doc)
    assert r.top_slice.min_depth_m == 18.0
    assert r.health.gas_alarm_ppm == 500.0 and r.health.on_primary_fault == "stop"
    assert r.health.on_secondary_fault == "stop"
    assert r.name == "rules"  # the file's stem when unnamed


def test_a_length_with_its_own_unit_wins_over_the_files() -> None:
    """A field written `2 ft` is 24 in whatever the file's default unit."""
    doc = _paper_doc()
    doc["top_slice"] = {**doc["top_slice"], "min_depth_of_closest_object": "2 ft"}
    assert _parse(doc).top_slice.min_depth_m == pytest.approx(24 * IN_M)


@pytest.mark.parametrize(
    ("section", "key", "value"),
    [
        ("scan", "scans_before_top_slice", -1),
        ("scan", "scans_before_top_slice", True),
        ("scan", "scans_before_top_slice", 1.5),
        ("scan", "rescan_after_top_slice", "yes"),
        ("top_slice", "min_depth_of_closest_object", -3),
        ("top_slice", "max_depth", "deep"),
        ("corners", "order", ["origin", "sideways"]),
        ("corners", "order", []),
        ("corners", "order", "origin"),
        ("health", "gas_alarm_ppm", -5),
        ("health", "gas_alarm_ppm", True),
        ("health", "gas_alarm_ppm", "high"),
        ("health", "primary", "panic"),
        ("keyhole", "non_destructive_tool", "primary"),  # the auger harms what it touches
        ("keyhole", "non_destructive_tool", "drill"),
    ],
)
def test_a_bad_value_is_refused_naming_its_field(section: str, key: str, value: object) -> None:
    """Negative, wrongly typed or unknown values raise RulebookError naming section.key."""
    doc = _paper_doc()
    doc[section] = {**doc.get(section, {}), key: value}
    with pytest.raises(RulebookError) as err:
        _parse(doc)
    assert re.match(rf"rules\.yaml(:\d+)?: {section}\.{key}:", str(err.value)), err.value


def test_zero_is_a_valid_length_and_count_but_not_an_alarm() -> None:
    """Zero is allowed for lengths and counts; a 0 ppm gas alarm (always sounding) is refused."""
    doc = _paper_doc()
    doc["scan"] = {**doc["scan"], "scans_before_top_slice": 0}
    doc["tolerance_zone"] = {"width": 0}
    r = _parse(doc)
    assert r.scan.scans_before_top_slice == 0 and r.tolerance_zone.width_m == 0.0
    doc["health"] = {"gas_alarm_ppm": 0}
    with pytest.raises(RulebookError, match=r"gas_alarm_ppm: expected a finite number above 0"):
        _parse(doc)


@pytest.mark.parametrize(
    ("change", "where"),
    [
        (lambda d: d.update(extras={}), "rules.yaml: extras:"),
        (lambda d: d["corners"].update(speed=3), "rules.yaml: corners.speed:"),
        (lambda d: d["middle"].clear(),
         "rules.yaml: middle.clearance_above_obstruction: expected the required key"),
        (lambda d: d.update(middle=4), "rules.yaml: middle:"),
        (lambda d: d.update(health=[1]), "rules.yaml: health:"),
        (lambda d: d.update(health={"scanner_head": "stop"}), "rules.yaml: health.scanner_head:"),
    ],
)
def test_a_bad_structure_is_refused_naming_where(
    change: Callable[[dict[str, Any]], None], where: str
) -> None:
    """Unknown sections and rules, missing rules and non-mappings each name where they are."""
    doc = _paper_doc()
    change(doc)
    with pytest.raises(RulebookError) as err:
        _parse(doc)
    head, rest = where.split(": ", 1)
    assert re.match(rf"{re.escape(head)}(:\d+)?: {re.escape(rest)}", str(err.value)), err.value


def test_not_a_mapping_or_not_yaml_is_one_line() -> None:
    """A list or broken YAML is one line naming the file."""
    for text in ("- 1\n- 2\n", "scan: [unclosed\n"):
        with pytest.raises(RulebookError) as err:
            parse_rulebook(text, "rules.yaml")
        assert str(err.value).startswith("rules.yaml: ") and "\n" not in str(err.value)


def test_a_missing_file_is_one_line(tmp_path: Path) -> None:
    """An unreadable path raises RulebookError naming it."""
    missing = tmp_path / "none.yaml"
    with pytest.raises(RulebookError) as err:
        load_rulebook(missing)
    assert str(err.value).startswith(f"{missing}: expected a rulebook file or a shipped name")


def test_a_rulebook_file_given_as_a_string_path_loads(tmp_path: Path) -> None:
    """A path written as a string is read from the file, not looked up among the shipped ones."""
    doc = _paper_doc()
    doc["name"] = "mine"
    path = tmp_path / "mine.yaml"
    path.write_text(yaml.safe_dump(doc))
    r = load_rulebook(str(path))
    assert r.name == "mine" and r.source == str(path)


def test_bare_numbers_are_inches_when_the_file_names_no_unit() -> None:
    """Without `units:` a rulebook's bare numbers are inches, as the paper writes them."""
    doc = _paper_doc()
    doc.pop("units")
    assert _parse(doc).top_slice.min_depth_m == 18 * IN_M


def test_one_loader_takes_a_name_a_file_a_text_or_a_parsed_rulebook(tmp_path: Path) -> None:
    """`load_rulebook` serves every command: a parsed rulebook as is, a file's text by its name."""
    keyhole = load_rulebook("keyhole")
    assert load_rulebook(keyhole) is keyhole
    text = (Path(__file__).parents[1] / "rex_bt" / "knowledge" / "keyhole.yaml").read_text()
    sent = load_rulebook(str(tmp_path / "gone.yaml"), text=text)  # a campaign worker's copy
    assert sent == replace(keyhole, source=str(tmp_path / "gone.yaml"))


def _rex_sources() -> list[tuple[str, ast.Module]]:
    root = Path(__file__).parents[1] / "rex_bt"
    return [(str(p.relative_to(root.parent)), ast.parse(p.read_text()))
            for p in sorted(root.rglob("*.py"))]


def test_one_class_is_named_rulebook() -> None:
    """The rulebook is `knowledge.rulebook.Rulebook`; no second class shares its name."""
    named = [where for where, tree in _rex_sources() for node in ast.walk(tree)
             if isinstance(node, ast.ClassDef) and node.name == "Rulebook"]
    assert named == ["rex_bt/knowledge/rulebook.py"]


def test_commands_load_rulebooks_through_the_one_loader() -> None:
    """Only the loader parses rulebook text (and the saved run's check, its write-back)."""
    parsing = sorted({where for where, tree in _rex_sources() for node in ast.walk(tree)
                      if isinstance(node, ast.Call) and isinstance(node.func, ast.Name)
                      and node.func.id == "parse_rulebook"})
    assert parsing == ["rex_bt/knowledge/rulebook.py", "rex_bt/run/state_values.py"]


def test_the_non_destructive_tool_defaults_to_the_air_knife() -> None:
    """keyhole.non_destructive_tool is the air knife unless a rulebook names another."""
    doc = _paper_doc()
    assert _parse(doc).keyhole.non_destructive_tool == "secondary"
    doc["keyhole"] = {"non_destructive_tool": "secondary"}
    assert _parse(doc).keyhole.non_destructive_tool == "secondary"
