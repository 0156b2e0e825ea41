"""The panel's words: values as an operator reads them, never Python's (`None`, `True`)."""

from __future__ import annotations

from typing import Any

NOTHING = "none"


def value_text(value: Any) -> str:
    """A blackboard value or a field in plain words (None -> "none", True -> "yes")."""
    if value is None or value == "None" or value == "":
        return NOTHING
    if isinstance(value, bool):
        return "yes" if value else "no"
    return str(value)


def tool_change_text(from_tool: str | None, to_tool: str) -> str:
    """"tool change: scanner -> primary", or "tool mounted: scanner" for the first tool."""
    if from_tool is None or from_tool == "None":
        return f"tool mounted: {to_tool}"
    return f"tool change: {from_tool} -> {to_tool}"


def guard_text(state: str, detail: str) -> str:
    """A guard's state and why, joined so the words never run together ("paused: a person...")."""
    shown = "clear" if state == "ok" else state
    detail = detail.strip()
    if not detail:
        return shown if state != "ok" else "clear (nothing to report)"
    return f"{shown}: {detail}"
