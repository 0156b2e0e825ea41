"""The rulebook's sections, one frozen dataclass per YAML section, each rule declared once.

A field without a default is required in every rulebook (and so is its section); a field with
one may be left out. Lengths are in metres, whatever unit the file is written in.

To add a rule: one field in its section, `name_m: float = field(default=0.0,
metadata=rule("yaml_key", "length"))` (kinds and default ranges: `rule_fields.KINDS`, `RANGES`;
narrow with `lo=`/`hi=`, list a choice's values with `choices=`), then its key in the YAML
files that set it; its consumer reads `rules.<section>.name_m`. The loader, the checks, the
one-line errors and the saved run's write-back (`rulebook_document`) follow from the field.
To add a section: a frozen dataclass here and one `Rulebook` field named as its YAML section,
`field(default_factory=NewRules, metadata=_SECTION)`; the state allow-list follows.
"""

from __future__ import annotations

import sys
from collections.abc import Mapping
from dataclasses import dataclass, field, is_dataclass

from rex_bt.knowledge.rule_fields import RuleSpec, rule
from robot.tools.registry import NON_DESTRUCTIVE_EXCAVATORS

HEALTH_ACTIONS = ("continue", "secondary", "stop")  # what follows a tool's fault (issue 6)


def _action(key: str) -> Mapping[str, RuleSpec]:
    """A health rule: what follows the fault of the tool `key` names."""
    return rule(key, "choice", choices=HEALTH_ACTIONS)


@dataclass(frozen=True)
class ScanRules:
    """When to scan (rule 2, paper steps 3 and 5)."""

    scans_before_top_slice: int = field(metadata=rule("scans_before_top_slice", "int"))
    rescan_after_top_slice: bool = field(metadata=rule("rescan_after_top_slice", "bool"))


@dataclass(frozen=True)
class TopSliceRules:
    """The primary's top slice over the whole footprint (rule 3)."""

    min_depth_m: float = field(metadata=rule("min_depth_of_closest_object", "length"))
    tolerance_m: float = field(metadata=rule("tolerance_above_object", "length"))
    max_depth_m: float = field(metadata=rule("max_depth", "length"))


@dataclass(frozen=True)
class CornerRules:
    """The primary's corner regions along the target (rule 4)."""

    order: tuple[str, ...] = field(metadata=rule("order", "corners"))
    clearance_m: float = field(metadata=rule("clearance", "length"))
    below_target_m: float = field(metadata=rule("below_target", "length"))
    wall_margin_m: float = field(metadata=rule("wall_margin", "length"))


@dataclass(frozen=True)
class MiddleRules:
    """The primary's middle regions (rule 5)."""

    clearance_m: float = field(metadata=rule("clearance_above_obstruction", "length"))


@dataclass(frozen=True)
class SecondaryRules:
    """The air knife's faces and obstacle groups (rule 7, SELP)."""

    beyond_target_m: float = field(metadata=rule("beyond_target", "length"))
    merge_distance_m: float = field(metadata=rule("merge_distance", "length"))
    trench_uncovered: bool = field(metadata=rule("trench_uncovered", "bool"))


@dataclass(frozen=True)
class ToleranceZoneRules:
    """No destructive command inside this zone of a known object."""

    width_m: float = field(metadata=rule("width", "length"))


@dataclass(frozen=True)
class HealthRules:
    """Status monitoring (paper 2.3.2): the gas alarm, and what follows a tool's fault."""

    gas_alarm_ppm: float = field(default=1000.0, metadata=rule("gas_alarm_ppm", "number",
                                                               unit="ppm"))
    on_scanner_sensor_fault: str = field(default="continue",  # scan with the other sensors
                                         metadata=_action("scanner_sensor"))
    on_scanner_fault: str = field(default="stop", metadata=_action("scanner"))
    on_primary_fault: str = field(default="secondary",  # the air knife alone, more slowly
                                  metadata=_action("primary"))
    on_secondary_fault: str = field(default="stop",  # work is left near an object
                                    metadata=_action("secondary"))


@dataclass(frozen=True)
class MotionRules:
    """How the arm moves."""

    blend_waypoints: bool = field(default=False,  # motions pass their waypoints moving
                                  metadata=rule("blend_waypoints", "bool"))
    serpentine_layers: bool = field(default=False,  # each dug layer starts where one ended
                                    metadata=rule("serpentine_layers", "bool"))
    cut_while_moving: bool = field(default=False,  # a lance cuts along its pass as it moves
                                   metadata=rule("cut_while_moving", "bool"))


@dataclass(frozen=True)
class KeyholeRules:
    """The keyhole trench planner (issue 12; `planner: keyhole`)."""

    margin_m: float = field(default=0.0381,  # the air-knife trench reaches this far past
                            metadata=rule("margin_beyond_target", "length"))
    zone_margin_m: float = field(default=0.0127,  # the auger keeps this much more than the zone
                                 metadata=rule("zone_margin", "length"))
    probe_uncertainty_m: float = field(default=0.0254,  # probe the target when less sure
                                       metadata=rule("probe_above_uncertainty", "length"))
    rescan_gain_m: float = field(default=0.0254,  # rescan only when the view tightens this much
                                 metadata=rule("rescan_min_gain", "length"))
    slit: bool = field(default=False,  # the air knife slits the trench's middle before the auger
                       metadata=rule("slit", "bool"))
    rescan_step_m: float = field(default=0.0,  # rescan after a layer this much deeper (0: at end)
                                 metadata=rule("rescan_step", "length"))
    # issue 24: the air knife's probe this long along the trench (0: the auger's whole stretch)
    probe_length_m: float = field(default=0.0, metadata=rule("probe_length", "length"))
    # the non-destructive tool that does the secondary work, where the truck carries it
    non_destructive_tool: str = field(default="secondary", metadata=rule(
        "non_destructive_tool", "choice", choices=NON_DESTRUCTIVE_EXCAVATORS,
        what="a non-destructive excavating tool, "))


@dataclass(frozen=True)
class MapRules:
    """Trust a scan over a map that is off; clear a record only after empty looks (issue 13)."""

    search_m: float = field(default=0.0,  # a scan may find a record this far off the map (0: no)
                            metadata=rule("search_radius", "length"))
    trusted_range_m: float = field(default=0.0,  # an empty scan counts against a record this close
                                   metadata=rule("trusted_range", "length"))
    clear_after_looks: int = field(default=0,  # empty looks from different heights clear a record
                                   metadata=rule("clear_after_empty_looks", "int"))


@dataclass(frozen=True)
class IdentityRules:
    """What was uncovered must be the target: its close view matches the work order (issue 28)."""

    min_confidence: float = field(default=0.9, metadata=rule("min_confidence", "fraction"))
    search: bool = field(default=False,  # a mismatch: trial slits across the drawn line
                         metadata=rule("search", "bool"))
    search_band_m: float = field(default=0.6096,  # the first slits reach this far each side
                                 metadata=rule("search_band", "length"))


@dataclass(frozen=True)
class RiskRules:
    """The strike risk the supervisor believes (issue 29)."""

    lines_per_m2: float = field(default=0.6,  # lines not where believed, per m2 of plan
                                metadata=rule("unmapped_lines_per_m2", "density"))
    max_strike_probability: float = field(default=1.0,  # the per-site budget (1: none)
                                          metadata=rule("max_strike_probability", "fraction"))


@dataclass(frozen=True)
class OpeningsRules:
    """An opening that fits the arm: bench the top of a hole where a link grazes it (issue 24)."""

    widen: bool = field(default=False,  # a link in the soil: bench the opening, then retry
                        metadata=rule("widen", "bool"))
    margin_m: float = field(default=0.0254,  # the bench reaches this far past the link's soil
                            metadata=rule("margin", "length"))
    max_widen_m: float = field(default=0.3048,  # at most this far past the opening (or the site)
                               metadata=rule("max_widen", "length"))
    max_depth_m: float = field(default=0.6096,  # only the upper part: benches at most this deep
                               metadata=rule("max_depth", "length"))
    max_benches: int = field(default=3,  # benches for one command before its failure stands
                             metadata=rule("max_benches", "int"))
    widen_shank: bool = field(default=False,  # the tool's own shank in the wall: widen it
                              metadata=rule("widen_shank", "bool"))
    max_per_domain: int = field(default=0,  # benches one operating domain may have (0: any)
                                metadata=rule("max_per_domain", "int"))


# the section classes, by name: what a saved run's rulebook may hold (`rex_bt.run.state_classes`)
SECTION_NAMES = tuple(sorted(name for name, obj in vars(sys.modules[__name__]).items()
                             if is_dataclass(obj) and obj.__module__ == __name__))
