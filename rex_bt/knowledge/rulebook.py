"""Rulebooks: every threshold and choice of the knowledge, loaded from YAML (`--rules FILE`)."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any, TypeVar

from rex_bt.errors import RulebookError, WorldFileError
from rex_bt.world.input_files import MAX_RULEBOOK_BYTES, InputFileError, read_input_bytes
from rex_bt.world.schema_check import Doc, Section, describe_value
from rex_bt.world.units import LENGTH_UNITS_M, UnitError, parse_length

T = TypeVar("T")

CORNERS = ("origin", "along_target")
SHIPPED = ("paper1985", "modern_18in", "improved", "keyhole")  # shipped rulebooks, by name
HEALTH_ACTIONS = ("continue", "secondary", "stop")  # what follows a tool's fault (issue 6)
PLANNERS = ("paper1985", "keyhole")  # which planning knowledge a rulebook's `planner:` picks


@dataclass(frozen=True)
class Rulebook:
    """The knowledge's parameters; lengths in metres."""

    name: str
    description: str
    scans_before_top_slice: int
    rescan_after_top_slice: bool
    top_slice_min_depth_m: float
    top_slice_tolerance_m: float
    top_slice_max_depth_m: float
    corner_order: tuple[str, ...]
    corner_clearance_m: float
    below_target_m: float
    wall_margin_m: float
    middle_clearance_m: float
    beyond_target_m: float
    merge_distance_m: float
    trench_uncovered: bool
    tolerance_zone_m: float
    source: str = "paper1985"
    gas_alarm_ppm: float = 1000.0  # the gas guard aborts above this reading [ppm]
    on_scanner_sensor_fault: str = "continue"  # one sensor failed: scan with the others
    on_scanner_fault: str = "stop"  # the whole scanner failed
    on_primary_fault: str = "secondary"  # the air knife alone, more slowly
    on_secondary_fault: str = "stop"  # work is left near an object
    blend_waypoints: bool = False  # motions pass their waypoints moving (robot.blend)
    planner: str = "paper1985"  # the paper's corners and middles, or the keyhole trench
    keyhole_margin_m: float = 0.0381  # the air-knife trench reaches this far past the target
    keyhole_zone_margin_m: float = 0.0127  # the auger keeps this much more than the zone
    keyhole_probe_uncertainty_m: float = 0.0254  # probe the target when less sure than this
    keyhole_rescan_gain_m: float = 0.0254  # rescan only when the view tightens this much
    map_search_m: float = 0.0  # a scan may find a mapped record this far off the map (0: never)
    map_trusted_range_m: float = 0.0  # an empty scan counts against a record this close (0: none)
    map_clear_after_looks: int = 0  # empty looks from different heights that clear a record
    keyhole_slit: bool = False  # the air knife slits the trench's middle before the auger
    keyhole_rescan_step_m: float = 0.0  # rescan after a layer this much deeper (0: once, at end)
    # issue 28: what was uncovered must be the target (its close view matches the work order)
    identity_min_confidence: float = 0.9  # an uncovered object is the target above this
    identity_search: bool = False  # a mismatch: trial slits across the drawn line, then wider
    identity_search_band_m: float = 0.6096  # the first slits reach this far each side [m]
    # issue 29: the strike risk the supervisor believes
    risk_lines_per_m2: float = 0.6  # lines not where the map or a scan puts them, per m2 of plan
    risk_max_strike_probability: float = 1.0  # the per-site budget (1: none)
    # issue 24: an opening that fits the arm: bench the top of a hole where a link grazes it
    openings_widen: bool = False  # a link in the soil: bench the opening for it, then retry
    openings_margin_m: float = 0.0254  # the bench reaches this far past the link's soil
    openings_max_widen_m: float = 0.3048  # and at most this far past the opening (or the site)
    openings_max_depth_m: float = 0.6096  # only the upper part: benches at most this deep
    openings_max_benches: int = 3  # benches for one command before its failure stands
    openings_widen_shank: bool = False  # the tool's own shank in the wall: widen it, any depth


_SCHEMA: dict[str, dict[str, str]] = {
    "scan": {"scans_before_top_slice": "int", "rescan_after_top_slice": "bool"},
    "top_slice": {
        "min_depth_of_closest_object": "length",
        "tolerance_above_object": "length",
        "max_depth": "length",
    },
    "corners": {"order": "corners", "clearance": "length", "below_target": "length",
                "wall_margin": "length"},
    "middle": {"clearance_above_obstruction": "length"},
    "secondary": {"beyond_target": "length", "merge_distance": "length",
                  "trench_uncovered": "bool"},
    "tolerance_zone": {"width": "length"},
}
_OPTIONAL: dict[str, dict[str, str]] = {  # sections a rulebook may leave out (defaults above)
    "health": {"gas_alarm_ppm": "number", "scanner_sensor": "action", "scanner": "action",
               "primary": "action", "secondary": "action"},
    "motion": {"blend_waypoints": "bool"},
    "keyhole": {"margin_beyond_target": "length", "zone_margin": "length",
                "probe_above_uncertainty": "length", "rescan_min_gain": "length",
                "slit": "bool", "rescan_step": "length"},
    # issue 13: trust a scan over a map that is off; clear a record only after empty looks
    "map": {"search_radius": "length", "trusted_range": "length",
            "clear_after_empty_looks": "int"},
    # issue 28: an exposure is a verified observation of the right pipe
    "identity": {"min_confidence": "fraction", "search": "bool", "search_band": "length"},
    # issue 29: the risk model's prior and the per-site budget
    "risk": {"unmapped_lines_per_m2": "density", "max_strike_probability": "fraction"},
    # issue 24: the top of a hole widened where an arm link grazes it
    "openings": {"widen": "bool", "margin": "length", "max_widen": "length",
                 "max_depth": "length", "max_benches": "int", "widen_shank": "bool"},
}
_REQUIRED_FIELDS = {  # section.rule -> Rulebook field
    "scan.scans_before_top_slice": "scans_before_top_slice",
    "scan.rescan_after_top_slice": "rescan_after_top_slice",
    "top_slice.min_depth_of_closest_object": "top_slice_min_depth_m",
    "top_slice.tolerance_above_object": "top_slice_tolerance_m",
    "top_slice.max_depth": "top_slice_max_depth_m",
    "corners.order": "corner_order",
    "corners.clearance": "corner_clearance_m",
    "corners.below_target": "below_target_m",
    "corners.wall_margin": "wall_margin_m",
    "middle.clearance_above_obstruction": "middle_clearance_m",
    "secondary.beyond_target": "beyond_target_m",
    "secondary.merge_distance": "merge_distance_m",
    "secondary.trench_uncovered": "trench_uncovered",
    "tolerance_zone.width": "tolerance_zone_m",
}
_OPTIONAL_FIELDS = {  # optional rule -> Rulebook field
    "health": {"gas_alarm_ppm": "gas_alarm_ppm", "scanner_sensor": "on_scanner_sensor_fault",
               "scanner": "on_scanner_fault", "primary": "on_primary_fault",
               "secondary": "on_secondary_fault"},
    "motion": {"blend_waypoints": "blend_waypoints"},
    "map": {"search_radius": "map_search_m", "trusted_range": "map_trusted_range_m",
            "clear_after_empty_looks": "map_clear_after_looks"},
    "identity": {"min_confidence": "identity_min_confidence", "search": "identity_search",
                 "search_band": "identity_search_band_m"},
    "risk": {"unmapped_lines_per_m2": "risk_lines_per_m2",
             "max_strike_probability": "risk_max_strike_probability"},
    "openings": {"widen": "openings_widen", "margin": "openings_margin_m",
                 "max_widen": "openings_max_widen_m", "max_depth": "openings_max_depth_m",
                 "max_benches": "openings_max_benches", "widen_shank": "openings_widen_shank"},
    "keyhole": {"margin_beyond_target": "keyhole_margin_m", "zone_margin": "keyhole_zone_margin_m",
                "probe_above_uncertainty": "keyhole_probe_uncertainty_m",
                "rescan_min_gain": "keyhole_rescan_gain_m", "slit": "keyhole_slit",
                "rescan_step": "keyhole_rescan_step_m"},
}
# The range of every kind of number (lengths in metres): a rulebook length beyond 100 m, a scan
# count beyond 100 or a gas alarm above 1e6 ppm (all gas) is a typo, not a rule. NaN and inf are
# refused everywhere: a NaN alarm would never compare above, switching the gas guard off.
RANGES: dict[str, tuple[float, float]] = {
    "length": (0.0, 100.0), "int": (0, 100), "number": (0.0, 1e6), "fraction": (0.0, 1.0),
    "density": (0.0, 100.0),
}


def shipped_names() -> tuple[str, ...]:
    """The rulebooks shipped in the knowledge folder, by name (paper1985 first, then sorted)."""
    folder = resources.files("rex_bt.knowledge")
    names = sorted(p.name.removesuffix(".yaml") for p in folder.iterdir()
                   if p.name.endswith(".yaml"))
    return tuple(sorted(names, key=lambda n: (n != "paper1985", n)))


def load_rulebook(path: str | Path | None = None) -> Rulebook:
    """Load the built-in `paper1985` when `path` is None, a shipped rulebook by name, or a file."""
    shipped = resources.files("rex_bt.knowledge")
    if path is None:
        return parse_rulebook(shipped.joinpath("paper1985.yaml").read_text(), "paper1985")
    if isinstance(path, str) and path in shipped_names() and not Path(path).exists():
        return parse_rulebook(shipped.joinpath(f"{path}.yaml").read_text(), path)
    name = str(path)
    try:
        raw = read_input_bytes(path, "a rulebook file", MAX_RULEBOOK_BYTES)
    except InputFileError as err:
        if err.found == "no such file":
            raise RulebookError(
                f"{name}: expected a rulebook file or a shipped name "
                f"({', '.join(shipped_names())}), found no such file"
            ) from None
        raise RulebookError(str(err)) from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as err:
        raise RulebookError(f"{name}: expected UTF-8 text, found undecodable byte "
                            f"0x{raw[err.start]:02x} at offset {err.start}") from None
    return parse_rulebook(text, name)


def _parse_doc(text: str, source: str) -> Doc:
    """Read the rulebook's YAML with the world files' reader; its errors become RulebookError.

    That reader gives the node/depth limits, duplicate keys and the line of every field.
    """
    try:
        return Doc(text, source)
    except WorldFileError as err:
        if err.field == "(yaml)":
            at = f" (line {err.line})" if err.line is not None else ""
            raise RulebookError(f"{source}: not valid YAML{at}: {err.found}") from None
        raise RulebookError(str(err)) from None


def parse_rulebook(text: str, source: str) -> Rulebook:
    """Validate a rulebook's YAML text; errors name the file, the line and the field."""
    doc = _parse_doc(text, source)
    top = doc.data
    if not isinstance(top, dict):
        raise RulebookError(f"{source}: expected a mapping of rule sections, "
                            f"found {describe_value(top)}")
    optional_keys = ("name", "description", "units", "planner", *_OPTIONAL)
    checked = _checked(lambda: Section.of(doc, "", top, tuple(_SCHEMA), optional_keys))
    unit = "in"
    if checked.has("units"):
        unit = _checked(lambda: checked.string("units", tuple(LENGTH_UNITS_M)))
    for key in ("name", "description"):
        if checked.has(key) and not isinstance(top[key], str | int | float):
            raise _error(doc, key, "a string", describe_value(top[key]))
    values: dict[str, Any] = {}
    for section, fields in _SCHEMA.items():
        body = _checked(lambda: checked.section(section, tuple(fields), ()))  # noqa: B023
        for key, kind in fields.items():
            values[f"{section}.{key}"] = _value(doc, f"{section}.{key}", body.raw(key), kind, unit)
    optional: dict[str, Any] = {}
    for section in _OPTIONAL:
        optional.update(_optional(doc, checked, section, unit))
    planner = top.get("planner", "paper1985")
    if planner not in PLANNERS:
        raise _error(doc, "planner", f"one of {', '.join(PLANNERS)}", describe_value(planner))
    return Rulebook(
        **optional,
        planner=planner,
        name=str(top.get("name", Path(source).stem)),
        description=str(top.get("description", "")),
        **{attr: values[key] for key, attr in _REQUIRED_FIELDS.items()},
        source=source,
    )


def rulebook_document(rules: Rulebook) -> dict[str, Any]:
    """`rules` as the YAML document `parse_rulebook` reads (lengths in metres), to check it again.

    A saved run's rulebook is data from a file: written back as a rulebook and parsed, it meets
    every check and range a rulebook file does (`rex_bt.run.state_values`).
    """
    doc: dict[str, Any] = {"name": rules.name, "description": rules.description,
                           "units": "m", "planner": rules.planner}
    kinds = {**{f"{s}.{k}": kind for s, fields in _SCHEMA.items() for k, kind in fields.items()},
             **{f"{s}.{k}": kind for s, fields in _OPTIONAL.items() for k, kind in fields.items()}}
    attrs = {**_REQUIRED_FIELDS, **{f"{s}.{k}": attr for s, fields in _OPTIONAL_FIELDS.items()
                                     for k, attr in fields.items()}}
    for key, attr in attrs.items():
        section, rule = key.split(".")
        value = getattr(rules, attr)
        if kinds[key] == "length":
            value = f"{value!r} m" if isinstance(value, float) else value
        elif kinds[key] == "corners":
            value = list(value) if isinstance(value, tuple) else value
        doc.setdefault(section, {})[rule] = value
    return doc


def _checked(build: Callable[[], T]) -> T:
    """Run one schema_check step, its WorldFileError becoming a RulebookError."""
    try:
        return build()
    except WorldFileError as err:
        raise RulebookError(str(err)) from None


def _error(doc: Doc, field: str, expected: str, found: str) -> RulebookError:
    return RulebookError(str(doc.error(field, expected, found)))


def _optional(doc: Doc, top: Section, section: str, unit: str) -> dict[str, Any]:
    """Read an optional section (`health:`, `motion:`) as Rulebook keyword arguments."""
    fields = _OPTIONAL[section]
    body = _checked(lambda: top.section(section, (), tuple(fields)))
    return {_OPTIONAL_FIELDS[section][key]: _value(doc, f"{section}.{key}", raw, fields[key], unit)
            for key, raw in body.data.items()}


def _value(doc: Doc, field: str, raw: object, kind: str, unit: str) -> Any:
    """One field, checked against its kind and its range (RANGES)."""
    lo, hi = RANGES.get(kind, (0.0, math.inf))
    found = describe_value(raw)
    if kind in ("number", "fraction"):
        number = raw if isinstance(raw, int | float) and not isinstance(raw, bool) else None
        if number is None or not math.isfinite(number) or not lo < number <= hi:
            top = f"{hi:.0f}" if kind == "number" else f"{hi:g}"
            raise _error(doc, field, f"a finite number above {lo:g} and at most {top}", found)
        return float(number)
    if kind == "density":  # zero is a rule (no unmapped lines); negative or NaN is not
        number = raw if isinstance(raw, int | float) and not isinstance(raw, bool) else None
        if number is None or not math.isfinite(number) or not lo <= number <= hi:
            raise _error(doc, field, f"a finite number from {lo:g} to {hi:g} per m2", found)
        return float(number)
    if kind == "action":
        if raw not in HEALTH_ACTIONS:
            raise _error(doc, field, f"one of {', '.join(HEALTH_ACTIONS)}", found)
        return raw
    if kind == "int":
        if isinstance(raw, bool) or not isinstance(raw, int) or not lo <= raw <= hi:
            raise _error(doc, field, f"a whole number from {lo:g} to {hi:g}", found)
        return raw
    if kind == "bool":
        if not isinstance(raw, bool):
            raise _error(doc, field, "true or false", found)
        return raw
    if kind == "corners":
        if (not isinstance(raw, list) or not raw or len(raw) > len(CORNERS)
                or any(not isinstance(c, str) or c not in CORNERS for c in raw)
                or len(set(raw)) < len(raw)):
            raise _error(doc, field, f"a list of distinct corners among {', '.join(CORNERS)}",
                         found if not isinstance(raw, list) else f"{raw!r}"[:80])
        return tuple(raw)
    try:
        length = parse_length(raw, unit)
    except UnitError as err:
        raise _error(doc, field, err.expected, err.found) from None
    if not lo <= length <= hi:
        raise _error(doc, field, f"a length from {lo:g} to {hi:g} m",
                     f"{length / LENGTH_UNITS_M[unit]:g} {unit}")
    return length
