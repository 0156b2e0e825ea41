"""One rule's declaration (YAML key, kind, unit, range) and the check and write-back it drives.

A rulebook section is a frozen dataclass whose every field carries `rule(...)` metadata: the
loader, the validator and the writer (`rulebook_document`) all read that one declaration, so a new
rule costs one field plus its YAML (`rex_bt.knowledge.rule_sections`).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from rex_bt.errors import RulebookError
from rex_bt.world.schema_check import Doc, describe_value
from rex_bt.world.units import LENGTH_UNITS_M, UnitError, parse_length

CORNERS = ("origin", "along_target")

# The default range of every kind of number (lengths in metres): a rulebook length beyond 100 m,
# a scan count beyond 100 or a gas alarm above 1e6 ppm (all gas) is a typo, not a rule. NaN and
# inf are refused everywhere: a NaN alarm would never compare above, switching the gas guard off.
RANGES: dict[str, tuple[float, float]] = {
    "length": (0.0, 100.0), "int": (0, 100), "number": (0.0, 1e6), "fraction": (0.0, 1.0),
    "density": (0.0, 100.0),
}
UNITS = {"length": "m", "density": "per m2", "fraction": "1", "int": "count"}  # by kind
KINDS = ("length", "int", "number", "fraction", "density", "bool", "choice", "corners")
_KEY = "rex_rule"  # the dataclass field metadata key that holds a RuleSpec


@dataclass(frozen=True)
class RuleSpec:
    """How one rule is written in YAML and checked: its key, kind, unit and range."""

    key: str  # the YAML key inside its section
    kind: str  # one of KINDS
    unit: str  # what the value is measured in ("" for a choice or a flag)
    lo: float
    hi: float
    choices: tuple[str, ...] = ()  # a choice's values
    what: str = ""  # a choice's expected text before "one of ..." ("a tool, ")


def rule(key: str, kind: str, *, unit: str | None = None, lo: float | None = None,
         hi: float | None = None, choices: tuple[str, ...] = (),
         what: str = "") -> Mapping[str, RuleSpec]:
    """Dataclass field metadata declaring a rule: `field(default=..., metadata=rule(...))`.

    Args:
        key: the rule's YAML key inside its section.
        kind: one of KINDS (how the YAML value is checked and written back).
        unit: what the value is measured in; None takes the kind's (`UNITS`).
        lo: the lowest value allowed; None takes the kind's (`RANGES`).
        hi: the highest value allowed; None takes the kind's.
        choices: the values a `choice` may take (required for that kind only).
        what: a choice's expected text before "one of ...", e.g. "a tool, ".

    Returns:
        The metadata mapping for `dataclasses.field`.

    Raises:
        ValueError: an unknown kind, or a choice without choices (a declaration's typo, found
            at import).
    """
    if kind not in KINDS:
        raise ValueError(f"rule {key!r}: unknown kind {kind!r}, expected one of {KINDS}")
    if (kind == "choice") != bool(choices):
        raise ValueError(f"rule {key!r}: choices are for the kind 'choice' and it needs them")
    low, high = RANGES.get(kind, (0.0, math.inf))
    return {_KEY: RuleSpec(key, kind, UNITS.get(kind, "") if unit is None else unit,
                           low if lo is None else lo, high if hi is None else hi,
                           tuple(choices), what)}


def spec_of(field: dataclasses.Field[Any]) -> RuleSpec:
    """The rule a section's field declares (TypeError for a field declared without `rule`)."""
    spec = field.metadata.get(_KEY)
    if not isinstance(spec, RuleSpec):
        raise TypeError(f"field {field.name!r} is not declared with rule(...)")
    return spec


def is_required(field: dataclasses.Field[Any]) -> bool:
    """A rule without a default must be in every rulebook."""
    return (field.default is dataclasses.MISSING
            and field.default_factory is dataclasses.MISSING)


def error(doc: Doc, field: str, expected: str, found: str) -> RulebookError:
    """A one-line RulebookError naming the file, the line, the field and what was expected."""
    return RulebookError(str(doc.error(field, expected, found)))


def _number(raw: object) -> float | None:
    return raw if isinstance(raw, int | float) and not isinstance(raw, bool) else None


def check_value(doc: Doc, field: str, raw: object, spec: RuleSpec, unit: str) -> Any:
    """One rule's YAML value, checked against its kind and range; lengths in metres.

    Args:
        doc: the rulebook being read (for the line of `field` in errors).
        field: the rule's path, `section.key`.
        raw: the YAML value.
        spec: the rule's declaration.
        unit: the file's length unit for bare numbers.

    Returns:
        The value as its section field holds it.

    Raises:
        RulebookError: the value is of the wrong kind or out of range.
    """
    lo, hi, kind, found = spec.lo, spec.hi, spec.kind, describe_value(raw)
    if kind in ("number", "fraction"):
        number = _number(raw)
        if number is None or not math.isfinite(number) or not lo < number <= hi:
            top = f"{hi:.0f}" if kind == "number" else f"{hi:g}"
            raise error(doc, field, f"a finite number above {lo:g} and at most {top}", found)
        return float(number)
    if kind == "density":  # zero is a rule (no unmapped lines); negative or NaN is not
        number = _number(raw)
        if number is None or not math.isfinite(number) or not lo <= number <= hi:
            raise error(doc, field, f"a finite number from {lo:g} to {hi:g} per m2", found)
        return float(number)
    if kind == "choice":
        if not isinstance(raw, str) or raw not in spec.choices:
            raise error(doc, field, f"{spec.what}one of {', '.join(spec.choices)}", found)
        return raw
    if kind == "int":
        if isinstance(raw, bool) or not isinstance(raw, int) or not lo <= raw <= hi:
            raise error(doc, field, f"a whole number from {lo:g} to {hi:g}", found)
        return raw
    if kind == "bool":
        if not isinstance(raw, bool):
            raise error(doc, field, "true or false", found)
        return raw
    if kind == "corners":
        return _corners(doc, field, raw, found)
    return _length(doc, field, raw, spec, unit)


def _corners(doc: Doc, field: str, raw: object, found: str) -> tuple[str, ...]:
    if (not isinstance(raw, list) or not raw or len(raw) > len(CORNERS)
            or any(not isinstance(c, str) or c not in CORNERS for c in raw)
            or len(set(raw)) < len(raw)):
        raise error(doc, field, f"a list of distinct corners among {', '.join(CORNERS)}",
                    found if not isinstance(raw, list) else f"{raw!r}"[:80])
    return tuple(raw)


def _length(doc: Doc, field: str, raw: object, spec: RuleSpec, unit: str) -> float:
    try:
        length = parse_length(raw, unit)
    except UnitError as err:
        raise error(doc, field, err.expected, err.found) from None
    if not spec.lo <= length <= spec.hi:
        raise error(doc, field, f"a length from {spec.lo:g} to {spec.hi:g} m",
                    f"{length / LENGTH_UNITS_M[unit]:g} {unit}")
    return length


def written_value(value: object, spec: RuleSpec) -> object:
    """A field's value as a rulebook file in metres writes it (`check_value` reads it back)."""
    if spec.kind == "length" and isinstance(value, float):
        return f"{value!r} m"
    if spec.kind == "corners" and isinstance(value, tuple):
        return list(value)
    return value
