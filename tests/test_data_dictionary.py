"""docs/DATA.md lists every runs.csv column and every event field, with the type the code has.

The types are derived here from `rex_bt.record.event_kinds` (the dataclasses the log is written
from) and the campaign's `ROW_FIELDS`, so the dictionary cannot drift from the code.
"""

from __future__ import annotations

import dataclasses
import typing
from pathlib import Path
from typing import Any

from rex_bt.campaign.execute import ROW_FIELDS
from rex_bt.record import event_kinds as ek
from rex_bt.world.geometry import Cuboid

DATA = Path(__file__).resolve().parents[1] / "docs" / "DATA.md"
_SCALARS = {int: "integer", float: "number", str: "string", bool: "boolean", Cuboid: "box"}


def json_type(hint: Any) -> str:
    """A field's JSON type in words: `number`, `list of number`, `box or null`, ..."""
    args = typing.get_args(hint)
    origin = typing.get_origin(hint)
    if type(None) in args:
        rest = [a for a in args if a is not type(None)]
        return f"{json_type(rest[0])} or null"
    if origin is typing.Literal:
        return "string: " + " or ".join(str(a) for a in args)
    if origin is tuple:
        return f"list of {json_type(args[0])}"
    if hint is typing.Any:
        return "any JSON"
    if origin is not None and issubclass(origin, typing.Mapping | dict):  # type: ignore[arg-type]
        return "object"
    return _SCALARS[hint]


def event_fields() -> dict[str, list[tuple[str, str]]]:
    """Each kind's data fields and their JSON types, in the dataclass's order."""
    out: dict[str, list[tuple[str, str]]] = {}
    for kind, cls in ek.KINDS.items():
        wire = ek._MotionJSON if kind == "motion" else cls  # the motion's flat JSON form
        hints = typing.get_type_hints(wire, vars(ek))
        out[kind] = [(f.name, json_type(hints[f.name])) for f in dataclasses.fields(wire)]
    return out


def _tables() -> dict[str, list[list[str]]]:
    """The rows of each `### name` section's table in DATA.md (the header row left out)."""
    tables: dict[str, list[list[str]]] = {}
    section = None
    for line in DATA.read_text().splitlines():
        if line.startswith("### "):
            section = line[4:].strip().strip("`")
            tables[section] = []
        elif section is not None and line.startswith("| `"):
            tables[section].append([c.strip().strip("`") for c in line.strip("|").split("|")])
    return tables


def test_every_event_kind_and_field_is_listed_with_its_type() -> None:
    """Each kind has a section; its table rows are the kind's fields, in order, with its types."""
    tables = _tables()
    for kind, fields in event_fields().items():
        rows = tables.get(kind)
        assert rows is not None, f"docs/DATA.md has no section for the event kind {kind!r}"
        assert [(r[0], r[1]) for r in rows] == fields, kind
        assert all(r[2] and r[3] for r in rows), f"{kind}: a field without unit or meaning"


def test_every_runs_csv_column_is_listed_in_order() -> None:
    """The runs.csv section lists ROW_FIELDS, in order, each with a type, unit and meaning."""
    rows = _tables()["runs.csv"]
    assert [r[0] for r in rows] == list(ROW_FIELDS)
    assert all(len(r) == 4 and all(r) for r in rows)


if __name__ == "__main__":  # print the event tables' skeleton (name | type), to fill a new kind
    for kind, fields in event_fields().items():
        print(f"### `{kind}`\n")
        for name, kind_type in fields:
            print(f"| `{name}` | {kind_type} | | |")
        print()
