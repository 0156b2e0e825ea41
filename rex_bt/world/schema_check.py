"""Reading a world file's YAML with the line of every field, and typed, checked access to it.

Every failure becomes a `WorldFileError` naming the file, the field path (`objects[1].section`),
what was expected, what was found and the YAML line that gives it.
"""

from __future__ import annotations

import difflib
import math
import re
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TypeVar

import yaml

from rex_bt.errors import WorldFileError
from rex_bt.world.input_files import (
    MAX_WORLD_BYTES,
    MAX_YAML_DEPTH,
    MAX_YAML_NODES,
    InputFileError,
    YamlLimitError,
    compose_limited,
    read_input_bytes,
)
from rex_bt.world.units import UnitError, format_length, parse_length

T = TypeVar("T")
_CONTROL = re.compile(r"[\x00-\x08\x0b\x0c\x0e-\x1f]")  # control characters but tab, LF, CR


def read_world_text(path: str | Path) -> str:
    """Return the text of a world file, or raise WorldFileError (missing, not regular, big)."""
    name = str(path) or "''"
    try:
        raw = read_input_bytes(path, "a world file", MAX_WORLD_BYTES)
    except InputFileError as err:
        raise WorldFileError(name, "(file)", err.what, err.found) from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as err:
        found = f"undecodable byte 0x{raw[err.start]:02x} at offset {err.start}"
        line = raw[: err.start].count(b"\n") + 1
        raise WorldFileError(name, "(file)", "UTF-8 text", found, line) from None
    return text


class Doc:
    """A parsed world file: its data plus the YAML line of every field path."""

    def __init__(self, text: str, source: str):
        self.source = source
        self.lines: dict[str, int] = {}
        self.default_unit: str | None = None
        control = _CONTROL.search(text)
        if control is not None:
            bad = control.start()
            raise WorldFileError(
                source, "(file)", "YAML text", f"control character {ord(text[bad]):#04x}",
                text[:bad].count("\n") + 1,
            )
        try:
            loader, node = compose_limited(text)
            try:
                self._visited = 0
                if node is not None:
                    self._index(node, "", 0)
                self.data: Any = None if node is None else loader.construct_document(node)
            finally:
                loader.dispose()
        except YamlLimitError as err:
            raise WorldFileError(source, "(yaml)", "a small world file", err.problem,
                                 err.line) from None
        except yaml.reader.ReaderError as err:
            found = f"the unacceptable character {err.character!r}"
            char_line = text[: err.position].count("\n") + 1
            raise WorldFileError(source, "(yaml)", "YAML text", found, char_line) from None
        except yaml.MarkedYAMLError as err:
            mark = err.problem_mark or err.context_mark
            line = mark.line + 1 if mark is not None else None
            problem = one_line(err.problem or err.context or "a syntax error")
            raise WorldFileError(source, "(yaml)", "valid YAML", problem, line) from None
        except WorldFileError:
            raise
        except (yaml.YAMLError, ValueError, TypeError, OverflowError, RecursionError) as err:
            # PyYAML raises ValueError for impossible dates, RecursionError for deep nesting
            found = one_line(f"{type(err).__name__}: {err}")
            raise WorldFileError(source, "(yaml)", "valid YAML", found) from None

    def _index(self, node: yaml.Node, path: str, depth: int) -> None:
        self._visited += 1
        if self._visited > MAX_YAML_NODES or depth > MAX_YAML_DEPTH:
            top_key = path.split("[")[0].split(".")[0] or "(top)"
            raise WorldFileError(
                self.source, top_key, "a small world file", "too many or too deeply "
                "nested YAML nodes", node.start_mark.line + 1,
            )
        if isinstance(node, yaml.MappingNode):
            seen: set[str] = set()
            for key_node, value_node in node.value:
                key = key_node.value if isinstance(key_node, yaml.ScalarNode) else "?"
                sub = f"{path}.{key}" if path else str(key)
                if key in seen and key != "<<":
                    raise WorldFileError(
                        self.source, one_line(sub), "each key once", f"a duplicate key {key!r}",
                        key_node.start_mark.line + 1,
                    )
                seen.add(key)
                self.lines.setdefault(sub, key_node.start_mark.line + 1)
                self._index(value_node, sub, depth + 1)
        elif isinstance(node, yaml.SequenceNode):
            for i, item in enumerate(node.value):
                sub = f"{path}[{i}]"
                self.lines.setdefault(sub, item.start_mark.line + 1)
                self._index(item, sub, depth + 1)

    def line_of(self, field: str) -> int | None:
        """Return the line of `field`, or of its closest ancestor that the YAML gives."""
        probe = field
        while probe:
            if probe in self.lines:
                return self.lines[probe]
            cut = max(probe.rfind("."), probe.rfind("["))
            probe = probe[:cut] if cut > 0 else ""
        return 1 if self.lines else None

    def error(self, field: str, expected: str, found: str) -> WorldFileError:
        """Build the error for `field`, with its line."""
        return WorldFileError(
            self.source, one_line(field), one_line(expected), one_line(found), self.line_of(field)
        )


def one_line(text: str, limit: int = 160) -> str:
    """Return `text` on one line (whitespace runs collapsed), cut to `limit` characters."""
    flat = " ".join(text.split())
    return flat if len(flat) <= limit else flat[: limit - 3] + "..."


def describe_value(value: object) -> str:
    """Return a short phrase for what the YAML gave, for 'found ...'."""
    if value is None:
        return "nothing (null)"
    kind = {dict: "a mapping", list: "a list", str: "the string", bool: "the boolean"}.get(
        type(value), f"the {type(value).__name__}"
    )
    if isinstance(value, dict | list):
        return kind
    return f"{kind} {value!r}"[:80]


@dataclass(frozen=True)
class Section:
    """A checked YAML mapping at `path`: only known keys, every required key present."""

    doc: Doc
    path: str
    data: dict[str, Any]

    @staticmethod
    def of(
        doc: Doc, path: str, value: object, required: tuple[str, ...], optional: tuple[str, ...]
    ) -> Section:
        """Check `value` is a mapping with string keys among `required` + `optional`."""
        where = path or "(top)"
        allowed = required + optional
        if not isinstance(value, dict):
            expected = f"a mapping with keys {', '.join(required or allowed)}"
            found = "an empty file" if value is None and not path else describe_value(value)
            raise doc.error(where, expected, found)
        for key in value:
            sub = f"{path}.{key}" if path else str(key)
            if not isinstance(key, str):
                raise doc.error(where, "string keys", f"the key {key!r}")
            if key not in allowed:
                close = difflib.get_close_matches(key, allowed, n=1, cutoff=0.5)
                hint = f" (did you mean '{close[0]}'?)" if close else ""
                raise doc.error(sub, f"one of {', '.join(allowed)}{hint}", f"unknown key {key!r}")
        for key in required:
            if key not in value:
                sub = f"{path}.{key}" if path else key
                raise doc.error(sub, f"the required key '{key}' in {where}", "no such key")
        return Section(doc, path, value)

    def sub_path(self, key: str) -> str:
        """Return the field path of `key`."""
        return f"{self.path}.{key}" if self.path else key

    def has(self, key: str) -> bool:
        """Tell whether the mapping gives `key`."""
        return key in self.data

    def raw(self, key: str) -> Any:
        """Return the value of `key` as the YAML gave it (None if absent)."""
        return self.data.get(key)

    def section(self, key: str, required: tuple[str, ...], optional: tuple[str, ...]) -> Section:
        """Return the nested mapping at `key`, checked; an absent optional mapping reads as {}."""
        value = self.data.get(key, {} if not required else None)
        return Section.of(self.doc, self.sub_path(key), value, required, optional)

    def convert(self, key: str, parse: Callable[[object], T], default: T | None = None) -> T:
        """Parse `key` with `parse` (which raises UnitError or ValueError), or give `default`."""
        if key not in self.data:
            if default is None:
                raise self.doc.error(self.sub_path(key), f"the required key '{key}'", "no such key")
            return default
        return convert_value(self.doc, self.sub_path(key), self.data[key], parse)

    def length(
        self, key: str, default: float | None = None, *, positive: bool = True
    ) -> float:
        """Return the length at `key` [m], in the file's unit when bare; positive unless told."""
        value = self.convert(key, self.doc_length, default)
        return check_positive(self.doc, self.sub_path(key), value, positive)

    def doc_length(self, value: object) -> float:
        """Parse a length [m] with the file-wide default unit."""
        return parse_length(value, self.doc.default_unit)

    def string(self, key: str, choices: tuple[str, ...] | None = None, default: str = "") -> str:
        """Return the string at `key`, one of `choices` when given."""
        if key not in self.data and default:
            return default
        value = self.data.get(key)
        field = self.sub_path(key)
        if not isinstance(value, str) or not value.strip():
            want = f"one of {', '.join(choices)}" if choices else "a non-empty string"
            raise self.doc.error(field, want, describe_value(value))
        if choices is not None and value not in choices:
            close = difflib.get_close_matches(value, choices, n=1, cutoff=0.5)
            hint = f" (did you mean '{close[0]}'?)" if close else ""
            raise self.doc.error(field, f"one of {', '.join(choices)}{hint}", repr(value))
        return value

    def boolean(self, key: str, default: bool) -> bool:
        """Return the boolean at `key`."""
        value = self.data.get(key, default)
        if not isinstance(value, bool):
            raise self.doc.error(self.sub_path(key), "true or false", describe_value(value))
        return value

    def items(self, key: str, *, min_items: int = 0) -> Iterator[tuple[str, Any]]:
        """Yield (path, value) of each element of the list at `key`."""
        value = self.data.get(key)
        field = self.sub_path(key)
        if not isinstance(value, list):
            raise self.doc.error(field, "a list", describe_value(value))
        if len(value) < min_items:
            raise self.doc.error(field, f"a list of at least {min_items}", f"{len(value)} items")
        for i, item in enumerate(value):
            yield f"{field}[{i}]", item


def convert_value(doc: Doc, field: str, value: object, parse: Callable[[object], T]) -> T:
    """Apply `parse` to `value`, turning its UnitError/ValueError into a WorldFileError."""
    try:
        return parse(value)
    except UnitError as err:
        raise doc.error(field, err.expected, err.found) from None
    except (ValueError, TypeError) as err:
        raise doc.error(field, str(err) or "a valid value", describe_value(value)) from None


# How a checked quantity is named and shown in 'expected'/'found' (SI unit of its parse_* result)
_QUANTITIES = {"length": ("size", ""), "duration": ("duration", "s"), "rate": ("rate", "m3/s"),
               "speed": ("speed", "m/s")}


def check_positive(doc: Doc, field: str, value: float, positive: bool = True,
                   kind: str = "length") -> float:
    """Return `value`, or raise unless it is finite and (if `positive`) > 0 else >= 0.

    The message speaks the quantity's own unit: lengths in the file's unit, durations in s,
    rates in m3/s, speeds in m/s.
    """
    if not math.isfinite(value) or (value <= 0.0 if positive else value < 0.0):
        noun, unit = _QUANTITIES[kind]
        want = f"a positive {noun}" if positive else f"a {noun} of zero or more"
        shown = format_length(value, doc.default_unit) if kind == "length" else f"{value:g} {unit}"
        raise doc.error(field, want, shown)
    return value


def vector(
    doc: Doc, field: str, value: object, n: int, parse: Callable[[object], float]
) -> list[float]:
    """Parse a list of exactly `n` quantities with `parse`."""
    if not isinstance(value, list) or len(value) != n:
        found = f"a list of {len(value)}" if isinstance(value, list) else describe_value(value)
        raise doc.error(field, f"a list of {n} lengths", found)
    return [convert_value(doc, f"{field}[{i}]", v, parse) for i, v in enumerate(value)]
