"""The attributes a state file may give REX's classes that are not dataclasses, with their types.

A dataclass's fields are checked against its own annotations (`state_classes.check_fields`); the
other saved classes set their attributes in `__init__`, where no annotation survives at run time,
so their types are listed here. A state file must give each such object exactly these attributes
(those with a class default may be absent), each of its type: a missing, unknown or mistyped
attribute is refused at load, instead of a traceback or an "internal bug" halt later in the run
(`ctx.model.objects = 5`). `tests/test_state_values.py` holds the table to what real saved runs of
every strategy and planner contain, so a new attribute cannot go unlisted.
"""

from __future__ import annotations

import dataclasses
import typing
from typing import Any

import numpy as np

from rex_bt.interface import Locate, ScanReport, TimedMotion, ToolName, WorkPass, WorkReport
from rex_bt.knowledge.decisions import Decision
from rex_bt.knowledge.fallbacks import Attempt
from rex_bt.knowledge.keyhole import KeyholePlanner
from rex_bt.knowledge.planning import Planner, ToolSizes
from rex_bt.knowledge.risk import StrikeRisk
from rex_bt.knowledge.rulebook import Rulebook
from rex_bt.record.events import Event
from rex_bt.record.tally import Tally
from rex_bt.run.state_classes import (  # the field checks' own type tests
    StateError,
    _conforms,
)
from rex_bt.sim.floor import Floor
from rex_bt.sim.metrics import ExposureShell, FirstStrike, GasModel
from rex_bt.sim.site import SimulatedSite
from rex_bt.sim.soil import SoilGrid
from rex_bt.sim.truth import TrueObjects
from rex_bt.strategies import Piece
from rex_bt.vocabulary import PathName
from rex_bt.world.geometry import Cuboid
from rex_bt.world.scenario_types import BuriedObject, GroundPhysics, Scenario
from rex_bt.world_model.identity import TargetRecord
from rex_bt.world_model.looks import Look
from rex_bt.world_model.objects import Domain, KnownObject, ModelChange, Rejected
from robot.boxes import Box

_PLANNER: dict[str, Any] = {
    "rules": Rulebook, "tools": ToolSizes, "tally": Tally, "decided": set[str],
    "skipped": list[Decision], "_secondary_queue": list[Decision], "_served": set[str]}
_KNOWLEDGE: dict[str, Any] = {"planner": Planner, "rules": Rulebook, "scans_done": int,
                              "pending": Decision | None,
                              # issue 28: the identity checks' own state
                              "_cleared": tuple[tuple[float, float], ...],
                              "_looked": tuple[str, ...], "changes": tuple[ModelChange, ...]}
_STRATEGY: dict[str, Any] = {"_extended": dict[tuple[str, str], Cuboid]}

ATTRIBUTE_TYPES: dict[str, dict[str, Any]] = {
    "rex_bt.interface.CountingLink": {"_ground": SimulatedSite, "sent": int, "received": int},
    "rex_bt.knowledge.evaluation.Knowledge": _KNOWLEDGE,
    "rex_bt.knowledge.choose.KeyholeKnowledge": {**_KNOWLEDGE, "planner": KeyholePlanner},
    "rex_bt.knowledge.planning.Planner": _PLANNER,
    "rex_bt.knowledge.keyhole.KeyholePlanner": {
        **_PLANNER, "_primary": list[Decision] | None, "_air": list[Decision] | None,
        "_probe": Decision | None, "_probe_sent": bool, "_coarse": Cuboid | None,
        "_rescan_checked": bool, "_rescan": Decision | None, "_slit": Decision | None,
        "_slit_planned": bool, "_slit_sent": bool, "_no_deeper": bool,
        "_looks": dict[str, tuple[float, ...]], "note": str, "_epoch": int,
        "risk": StrikeRisk | None, "_cut": Decision | None, "_cut_sent": bool},
    "rex_bt.machine.Machine": {
        "arm": type(None), "site_box": Box, "tool_change_s": float, "sweep_speed_m_s": float,
        "rates": dict[str, float], "q": np.ndarray, "blend_waypoints": bool, "find_grazes": bool,
        "serpentine": bool, "cut_while_moving": bool,
        "tool": ToolName | None, "tool_changes": int, "free_space": list[Box],
        "_no_fit": set[tuple[str, str, tuple[Cuboid, ...]]]},
    "rex_bt.record.events.EventBus": {"_listeners": list, "events": list[Event],
                                   "_record": bool, "t_s": float, "tick": int},
    "rex_bt.sim.metrics.ExposureShell": {"cells": tuple[np.ndarray, ...], "count": int},
    "rex_bt.sim.metrics.GasModel": {"_leaks_at_s": list[float], "_peaks_ppm": list[float]},
    "rex_bt.sim.site.SimulatedSite": {
        "scenario": Scenario, "truth": TrueObjects, "soil": SoilGrid, "_seed": int,
        "_now_s": float, "_job": type(None), "_report": ScanReport | WorkReport | None,
        "_strikes_by_object": dict[str, int], "_strikes": int,
        "_strikes_by_cause": dict[str, int], "_reported": set[str], "_belief_zones": type(None),
        "physics": GroundPhysics, "clutter": tuple[BuriedObject, ...],
        "_min_primary_clearance_m": float, "_gas": GasModel, "exposure_shell": ExposureShell,
        "floor": Floor, "first_strike": FirstStrike | None,
        "_arm_passes": tuple[WorkPass, ...], "_arm_elapsed_s": float,
        "_free": tuple[TimedMotion, float] | None, "base_pose": tuple[float, float, float]},
    "rex_bt.sim.soil.SoilGrid": {
        "resolution_m": float, "origin_m": tuple[float, float, float], "bounds": Cuboid,
        "shape": tuple[int, int, int], "cell_volume_m3": float, "_removed_by": np.ndarray,
        "_object_id": np.ndarray, "_removed_cells": dict[int, int]},
    "rex_bt.sim.truth.TrueObjects": {"objects": tuple[BuriedObject, ...]},
    "rex_bt.strategies.ElementControl": _STRATEGY,
    "rex_bt.strategies.SequenceControl": _STRATEGY,
    "rex_bt.strategies.VolumeControl": _STRATEGY,
    "rex_bt.world_model.model.WorldModel": {
        "site": Cuboid, "map_search_m": float, "objects": dict[str, KnownObject],
        "target_name": str, "target_identified": bool, "domains": list[Domain],
        "operating": Domain | None, "_found": int, "worked": tuple[Cuboid, ...],
        # issue 28: the work order's record and what the close views and the locator said
        "record": TargetRecord | None, "min_confidence": float, "target_confidence": float,
        "rejected": tuple[Rejected, ...], "target_epoch": int, "drawn": KnownObject | None,
        "mapped": frozenset[str], "records": dict[str, TargetRecord],
        "drawn_at": dict[str, tuple[Cuboid, float]],
        "locate": Locate | None, "search_reach_m": float,
        "looks": tuple[Look, ...]},  # issue 29: the scans as made
}
# the run's blackboard keys, saved with its RunContext (`RunContext.__getstate__`)
BLACKBOARD_TYPES: dict[str, Any] = {
    "path": PathName, "failure": str | None, "attempts": tuple[Attempt, ...],
    "alternatives": tuple[Decision, ...], "decision": Decision | None, "pieces": list[Piece],
    "pending": Decision | None}
# RunContext's own extra attributes in a file: its blackboard (see BLACKBOARD_TYPES)
EXTRA_ATTRIBUTES: dict[str, frozenset[str]] = {
    "rex_bt.behaviours.context.RunContext": frozenset({"_blackboard", "_blackboard_path"})}


def check_names(cls: type, name: str, attrs: dict[str, Any], where: str) -> None:
    """Refuse attributes a saved object of `cls` cannot have, or a listed one it lacks.

    Args:
        cls: the class of the object being built.
        name: the class's `module.Class`.
        attrs: the attribute names the file gives.
        where: the path in the document, for the message.

    Raises:
        StateError: an attribute too many or missing.
    """
    if dataclasses.is_dataclass(cls):
        known = {f.name for f in dataclasses.fields(cls)} | EXTRA_ATTRIBUTES.get(name, set())
        required: set[str] = set()
    elif name in ATTRIBUTE_TYPES:
        known = set(ATTRIBUTE_TYPES[name])
        required = {a for a in known if not hasattr(cls, a)}  # a class default may stand in
    else:
        return
    unknown = sorted(set(attrs) - known)
    if unknown:
        raise StateError(f"{where} ({name}): expected only its own fields, found the "
                         f"attribute {unknown[0]!r}")
    missing = sorted(required - set(attrs))
    if missing:
        raise StateError(f"{where} ({name}): expected the attribute {missing[0]!r}, found none")


def check_attribute_types(obj: object, name: str) -> None:
    """Refuse a built object of a listed class whose attribute does not fit its type.

    Args:
        obj: the object built from the file.
        name: its class's `module.Class`.

    Raises:
        StateError: an attribute of the wrong type.
    """
    hints = ATTRIBUTE_TYPES.get(name)
    if hints is None:
        return
    for attr, hint in hints.items():
        if attr in vars(obj) and not _conforms(vars(obj)[attr], hint):
            raise StateError(f"{name}.{attr}: expected {_described(hint)}, "
                             f"found {type(vars(obj)[attr]).__name__}")


def check_blackboard(keys: object, path: object) -> None:
    """Refuse a saved blackboard with a key the run does not use, or a value of the wrong type.

    Args:
        keys: the saved blackboard's keys and values.
        path: the path in the document, for the message.

    Raises:
        StateError: an unknown key or a value of the wrong type.
    """
    if not _conforms(path, PathName):
        raise StateError(f"RunContext._blackboard_path: expected {_described(PathName)}, "
                         f"found {path!r}"[:160])
    if not isinstance(keys, dict):
        raise StateError(f"RunContext._blackboard: expected a dict, found {type(keys).__name__}")
    for key, value in keys.items():
        hint = BLACKBOARD_TYPES.get(key) if isinstance(key, str) else None
        if hint is None:
            raise StateError(f"RunContext._blackboard: expected keys among "
                             f"{', '.join(BLACKBOARD_TYPES)}, found {key!r}"[:160])
        if not _conforms(value, hint):
            raise StateError(f"RunContext._blackboard[{key!r}]: expected {_described(hint)}, "
                             f"found {type(value).__name__}")


def _described(hint: Any) -> str:
    """The type as written (`dict[str, KnownObject]`, `Optional[Literal['scanner', ...]]`)."""
    if typing.get_origin(hint) is not None:
        return str(hint).replace("typing.", "").replace("rex_bt.", "")[:100]
    return getattr(hint, "__name__", None) or str(hint)
