"""A rule's declaration (key, kind, unit, range) drives its check and its write-back."""

from __future__ import annotations

from dataclasses import dataclass, field, fields

import pytest

from rex_bt.errors import RulebookError
from rex_bt.knowledge.rule_fields import (
    RuleSpec,
    check_value,
    is_required,
    rule,
    spec_of,
    written_value,
)
from rex_bt.world.schema_check import Doc
from rex_bt.world.units import IN_M

DOC = Doc("probe:\n  reach: 3\n", "r.yaml")


@dataclass(frozen=True)
class _Probe:
    reach_m: float = field(metadata=rule("reach", "length", hi=2.0))
    tries: int = field(default=3, metadata=rule("tries", "int"))
    loose: float = 0.0  # no rule(...): not a rule


def test_an_unknown_kind_is_refused_where_it_is_declared() -> None:
    """A declaration's typo (`"lenght"`) fails at import, not when a rulebook is read."""
    with pytest.raises(ValueError, match="unknown kind 'lenght'"):
        rule("reach", "lenght")


def test_a_declaration_takes_its_kinds_unit_and_range_unless_told() -> None:
    """A length is in metres from 0 to 100 m unless its declaration narrows the range."""
    reach, tries, _ = fields(_Probe)
    assert spec_of(reach) == RuleSpec("reach", "length", "m", 0.0, 2.0)
    assert spec_of(tries) == RuleSpec("tries", "int", "count", 0, 100)
    assert is_required(reach) and not is_required(tries)


def test_a_declared_range_is_the_one_checked() -> None:
    """3 m against a rule declared up to 2 m is one line naming file, line, field and range."""
    spec = spec_of(fields(_Probe)[0])
    with pytest.raises(RulebookError) as err:
        check_value(DOC, "probe.reach", 3, spec, "m")
    assert str(err.value) == ("r.yaml:2: probe.reach: expected a length from 0 to 2 m, "
                              "found 3 m")
    assert check_value(DOC, "probe.reach", 2, spec, "m") == 2.0
    assert check_value(DOC, "probe.reach", 12, spec, "in") == pytest.approx(12 * IN_M)


def test_a_field_declared_without_rule_is_no_rule() -> None:
    """A section field without `rule(...)` metadata is a programming error, named."""
    with pytest.raises(TypeError, match="'loose' is not declared with rule"):
        spec_of(fields(_Probe)[2])


@pytest.mark.parametrize(("kind", "value"), [
    ("length", 0.1524), ("corners", ("along_target", "origin")), ("bool", True),
    ("int", 7), ("number", 1000.0), ("fraction", 0.01), ("density", 0.0),
    ("choice", "vacuum"),
])
def test_what_is_written_back_reads_back_the_same(kind: str, value: object) -> None:
    """Every kind written as a metres file writes it is read back to the same value."""
    choices = ("air_knife", "vacuum") if kind == "choice" else ()
    spec = rule("x", kind, choices=choices)["rex_rule"]
    assert check_value(DOC, "s.x", written_value(value, spec), spec, "m") == value


def test_a_choice_names_what_it_expects_and_its_values() -> None:
    """A choice declared with its values refuses any other in one line listing them."""
    spec = rule("tool", "choice", choices=("air_knife", "vacuum"), what="a gentle tool, ")
    with pytest.raises(RulebookError) as err:
        check_value(DOC, "probe.tool", "auger", spec["rex_rule"], "m")
    assert str(err.value).endswith(
        "probe.tool: expected a gentle tool, one of air_knife, vacuum, found the string 'auger'")
    with pytest.raises(ValueError, match="choices are for the kind 'choice'"):
        rule("tool", "choice")
