"""The rulebook's sections: every YAML key declared once, every declaration checked and written."""

from __future__ import annotations

import re
from dataclasses import fields, replace
from importlib import resources
from typing import Any, get_type_hints

import pytest
import yaml

from rex_bt.errors import RulebookError
from rex_bt.knowledge import rule_sections
from rex_bt.knowledge.rule_fields import spec_of
from rex_bt.knowledge.rulebook import (
    SHIPPED,
    Rulebook,
    load_rulebook,
    parse_rulebook,
    rulebook_document,
)
from rex_bt.run.state_classes import ALLOWED_NAMES

HEADER = ("name", "description", "units", "planner")
SECTIONS = {f.name: get_type_hints(Rulebook)[f.name] for f in fields(Rulebook)
            if f.name not in (*HEADER, "source")}
RULES = [(section, spec_of(f).key) for section, cls in SECTIONS.items() for f in fields(cls)]


def _shipped(name: str) -> dict[str, Any]:
    text = resources.files("rex_bt.knowledge").joinpath(f"{name}.yaml").read_text()
    doc = yaml.safe_load(text)
    assert isinstance(doc, dict)
    return doc


def test_the_sections_are_todays_yaml_sections() -> None:
    """One section class per YAML section of the shipped rulebooks, the same names, no others."""
    in_files = {key for name in SHIPPED for key in _shipped(name) if key not in HEADER}
    assert set(SECTIONS) == in_files
    assert all(cls.__module__ == rule_sections.__name__ for cls in SECTIONS.values())


@pytest.mark.parametrize("name", SHIPPED)
def test_every_shipped_key_is_declared_once_and_written_back(name: str) -> None:
    """Each section.key of a shipped file is one declaration; the write-back reads back equal."""
    keys = [(section, key) for section, key in RULES]
    assert len(keys) == len(set(keys))
    file = _shipped(name)
    assert {(s, k) for s, body in file.items() if s not in HEADER for k in body} <= set(keys)
    rules = load_rulebook(name)
    doc = rulebook_document(rules)
    assert {(s, k) for s, body in doc.items() if s not in HEADER for k in body} == set(keys)
    again = parse_rulebook(yaml.safe_dump(doc, sort_keys=False), "again.yaml")
    assert replace(again, source=rules.source) == rules
    assert rules.keyhole.slit is bool(file.get("keyhole", {}).get("slit", False))


@pytest.mark.parametrize(("section", "key"), RULES, ids=[f"{s}.{k}" for s, k in RULES])
def test_every_declared_rule_is_checked_by_name(section: str, key: str) -> None:
    """A mapping where any declared rule belongs is one line naming file, section.key, expected."""
    doc = _shipped("paper1985")
    doc[section] = {**doc.get(section, {}), key: {"not": "a rule"}}
    with pytest.raises(RulebookError) as err:
        parse_rulebook(yaml.safe_dump(doc), "rules.yaml")
    assert re.match(rf"rules\.yaml:\d+: {section}\.{key}: expected .+, found ", str(err.value))
    assert "\n" not in str(err.value)


def test_a_saved_run_may_hold_every_section() -> None:
    """The state file's allow-list admits each section class a rulebook holds, by module path."""
    allowed = ALLOWED_NAMES[rule_sections.__name__]
    assert {cls.__name__ for cls in SECTIONS.values()} == set(allowed)
