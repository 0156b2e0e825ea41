"""Identity (issue 28): matching a close view against the work order's record of the target."""

from __future__ import annotations

from dataclasses import replace

from rex_bt.interface import Observation
from rex_bt.world.geometry import Cuboid
from rex_bt.world.scenario_types import MapRecord
from rex_bt.world_model.identity import TargetRecord, describe_view, long_axis, match

IN = 0.0254
FT = 0.3048
MAIN = TargetRecord("gas_main", (6 * IN, 6 * IN), "steel", True, 0)  # 6 in steel along x
NOISY = 0.00635  # the realistic view's section sigma [m]
CONFUSION = 0.1


def _view(width_in: float, height_in: float | None = None, material: str = "steel",
          axis: int | None = 0, sigma_m: float = NOISY, confusion: float = CONFUSION,
          bare: tuple[tuple[float, float], ...] = ((0.0, 5 * FT),)) -> Observation:
    h = width_in if height_in is None else height_in
    return Observation((width_in * IN, h * IN), material, axis, bare, sigma_m, confusion)


def test_an_exact_view_of_the_target_is_sure() -> None:
    """The record's own section, class and axis, seen with a realistic view: confidence > 0.99."""
    assert match(MAIN, _view(6)).confidence > 0.99


def test_an_ideal_exact_view_is_sure_too() -> None:
    """An exact (ideal ground) view of the record's section and class: confidence > 0.99."""
    assert match(MAIN, _view(6, sigma_m=0.0, confusion=0.0)).confidence > 0.99


def test_a_2_in_service_is_not_a_6_in_main() -> None:
    """A 2 in steel line along the target's axis is not the 6 in main: confidence < 0.01."""
    verdict = match(MAIN, _view(2))
    assert verdict.confidence < 0.01
    assert "2 in" in verdict.why and "6 in" in verdict.why


def test_a_view_along_the_other_axis_is_never_the_target() -> None:
    """A perfect 6 in steel section running along y, or no axis at all: confidence 0."""
    across = match(MAIN, _view(6, axis=1))
    assert across.confidence == 0.0
    assert "runs along y" in across.why
    assert match(MAIN, _view(6, axis=None)).confidence == 0.0


def test_a_look_alike_class_is_less_sure_than_the_same_class() -> None:
    """Cast iron seen for a steel record matches less surely than steel; plastic not at all."""
    same = match(MAIN, _view(6)).confidence
    lookalike = match(MAIN, _view(6, material="cast_iron")).confidence
    other = match(MAIN, _view(6, material="plastic"))
    assert 0.0 < lookalike < same
    assert other.confidence == 0.0
    assert "plastic" in other.why


def test_a_view_with_no_confusion_rules_out_the_look_alike() -> None:
    """A view that states no class confusion, showing the look-alike class, is not the target."""
    assert match(MAIN, _view(6, material="cast_iron", confusion=0.0)).confidence == 0.0


def test_confidence_falls_as_the_section_moves_off_the_record() -> None:
    """6, 6.5, 7, 8 in seen for a 6 in record: the confidence never rises."""
    values = [match(MAIN, _view(w)).confidence for w in (6.0, 6.5, 7.0, 8.0)]
    assert values == sorted(values, reverse=True)
    assert values[-1] < 0.01


def test_the_record_of_a_map_entry() -> None:
    """TargetRecord.of a 6 in pipe along y drawn on the map: section, class, gas and axis y."""
    bounds = Cuboid((1 * FT - 3 * IN, 0.0, -4 * FT - 3 * IN),
                    (1 * FT + 3 * IN, 5 * FT, -4 * FT + 3 * IN))
    record = TargetRecord.of(MapRecord("main", "target", "steel", bounds, 3 * IN, True))
    assert record.axis == 1 == long_axis(bounds)
    assert record.section_m[0] == 6 * IN and abs(record.section_m[1] - 6 * IN) < 1e-9
    assert (record.material, record.carries_gas) == ("steel", True)
    assert record.describe() == "6 in steel"


def test_describe_view_says_section_class_axis_and_bare_length() -> None:
    """describe_view: `6.1 in steel along x over 72 in`, the bare spans summed."""
    seen = _view(6.1, bare=((0.0, 36 * IN), (40 * IN, 76 * IN)))
    assert describe_view(seen) == "6.1 in steel along x over 72 in"


def test_describe_view_of_an_oblong_block() -> None:
    """describe_view of an oblong section with no axis: `width x height`, no direction."""
    seen = replace(_view(8, 4, material="cast_iron", axis=None), bare_m=((0.0, 12 * IN),))
    assert describe_view(seen) == "8.0 x 4.0 in cast iron over 12 in"
