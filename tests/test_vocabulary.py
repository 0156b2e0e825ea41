"""The supervisor's words: which tool each activity plans for."""

from __future__ import annotations

from rex_bt.vocabulary import TOOL_OF, WORK_ACTIVITIES, tool_of


def test_each_activity_plans_for_its_registry_tool() -> None:
    """With the air knife as the rule's tool, every activity plans for its default tool."""
    carried = ("primary", "secondary")
    assert {a: tool_of(a, "secondary", carried) for a in WORK_ACTIVITIES} == TOOL_OF


def test_the_rules_tool_takes_the_secondary_work_only_where_the_truck_carries_it() -> None:
    """A rule's non-destructive tool serves secondary work if carried; else the air knife does."""
    assert tool_of("secondary", "vacuum", ("primary", "secondary", "vacuum")) == "vacuum"
    assert tool_of("secondary", "vacuum", ("primary", "secondary")) == "secondary"
    assert tool_of("primary", "vacuum", ("primary", "secondary", "vacuum")) == "primary"
