"""Which classes a state file may name (the allow-list), and whether built fields fit their types.

`rex_bt.run.state_codec` encodes, checks and builds the object graph; this module is what it
trusts: `allowed()` (module.Class -> class, imported by us, never by the file), the classes that
keep their own state (`OWN_STATE`), and `check_fields`, which holds every built dataclass's
fields against its annotations.
"""

from __future__ import annotations

import dataclasses
import importlib
import types
import typing
from functools import cache
from typing import Any, cast

import numpy as np

from rex_bt.errors import RexError
from rex_bt.knowledge.rule_sections import SECTION_NAMES
from rex_bt.record.event_kinds import KINDS

# module -> class names a state file may contain (everything a halted run's context and ground
# hold; the pinocchio arm and the event listeners are left out and rebuilt on load)
ALLOWED_NAMES: dict[str, tuple[str, ...]] = {
    "rex_bt.behaviours.context": ("RunContext",),
    "rex_bt.record.events": ("Event", "EventBus"),
    "rex_bt.record.event_kinds": tuple(sorted(cls.__name__ for cls in KINDS.values())),
    "rex_bt.world.geometry": ("Cuboid", "TwoPoint"),
    "rex_bt.interface": ("CountingLink", "SiteSensors", "ScanCommand", "WorkCommand", "WorkPass",
                         "Detection", "Contact", "ScanReport", "WorkReport", "TimedMotion",
                         "Observation", "Locate"),
    "rex_bt.knowledge.decisions": ("Decision",),
    "rex_bt.knowledge.evaluation": ("Knowledge",),
    "rex_bt.knowledge.fallbacks": ("Attempt",),
    "rex_bt.knowledge.planning": ("Planner", "ToolSizes"),
    "rex_bt.knowledge.choose": ("KeyholeKnowledge",),
    "rex_bt.knowledge.keyhole": ("KeyholePlanner",),
    "rex_bt.knowledge.unseen": ("LookRules",),
    "rex_bt.knowledge.trench": ("AugerBlock", "Station", "Zone"),
    "rex_bt.knowledge.site_frame": ("TargetFrame",),
    "rex_bt.knowledge.rulebook": ("Rulebook",),
    "rex_bt.knowledge.rule_sections": SECTION_NAMES,  # every section a rulebook holds
    "rex_bt.machine": ("Machine",),
    "rex_bt.record.results": ("Step", "Strike"),
    "rex_bt.world_model.identity": ("TargetRecord",),
    "rex_bt.knowledge.risk": ("Contribution", "StrikeRisk"),
    "rex_bt.safety.faults": ("FaultSchedule",),
    "rex_bt.safety.interrupted": ("Interrupted", "Resend"),
    "rex_bt.safety.monitor": ("GuardState", "SafetyMonitor"),
    "rex_bt.world.scenario_types": ("BuriedObject", "ExcavatorSpec", "Fault", "GroundPhysics",
                              "GroundTruth", "LocatorSpec", "MapRecord", "ScannerSpec", "Scenario",
                              "SensorSpec", "Site", "SiteSpec", "Tools", "Truck", "UtilityMap"),
    "rex_bt.grounds.transcript": ("Exchange", "Transcript"),  # a transcript file's classes
    "rex_bt.sim.floor": ("Floor",),
    "rex_bt.sim.metrics": ("ExposureShell", "GasModel", "FirstStrike"),
    "rex_bt.sim.site": ("SimulatedSite",),
    "rex_bt.sim.soil": ("SoilGrid",),
    "rex_bt.sim.truth": ("TrueObjects",),
    "rex_bt.run.saved": ("SavedRun",),
    "rex_bt.strategies": ("ElementControl", "Piece", "SequenceControl", "VolumeControl"),
    "rex_bt.record.tally": ("Tally",),
    "rex_bt.world_model.model": ("WorldModel",),
    "rex_bt.world_model.objects": ("Domain", "KnownObject", "Rejected"),
    "rex_bt.world_model.looks": ("Look",),
    "robot.boxes": ("Box",),
}
# classes whose own __getstate__ says what is state: the blackboard keys (RunContext), and the
# ground without its callback into the live run (SimulatedSite; the runner re-attaches it)
# and a recorded motion, whose samples may not be made yet (`TimedMotion.deferred`)
OWN_STATE = frozenset({"rex_bt.behaviours.context.RunContext", "rex_bt.sim.site.SimulatedSite",
                       "rex_bt.interface.TimedMotion"})


class StateError(RexError):
    """A state file cannot be read back (or a run cannot be written as one)."""


@cache
def allowed() -> dict[str, type]:
    """`module.Class` -> class, for every class a state file may name (imported by us).

    Returns:
        `module.Class` -> class, for every allow-listed class.
    """
    table: dict[str, type] = {}
    for module_name, names in ALLOWED_NAMES.items():
        module = importlib.import_module(module_name)
        for name in names:
            cls = getattr(module, name, None)
            if isinstance(cls, type):
                table[f"{module_name}.{name}"] = cls
    return table


def _class_name(cls: type) -> str:
    return f"{cls.__module__}.{cls.__qualname__}"


def class_name(cls: type) -> str:
    """`module.Class`, as a state file names a class.

    Returns:
        The class's `module.Class`.
    """
    return f"{cls.__module__}.{cls.__qualname__}"


# -- field types ------------------------------------------------------------------------------
@cache
def _hints(cls: type) -> dict[str, Any]:
    try:
        return typing.get_type_hints(cls)
    except Exception:
        return {}


def _conforms(value: Any, hint: Any, depth: int = 0) -> bool:
    if depth > 6 or hint is Any or isinstance(hint, (str, typing.TypeVar)):
        return True
    origin = typing.get_origin(hint)
    args = typing.get_args(hint)
    if origin in (typing.Union, types.UnionType):
        return any(_conforms(value, a, depth + 1) for a in args)
    if origin is typing.Literal:
        return value in args
    if origin is typing.ClassVar or hint is type(None):
        return value is None if hint is type(None) else True
    if origin is not None:
        if not isinstance(origin, type):
            return True
        if not isinstance(value, origin):
            return False
        value = cast(Any, value)
        if origin is tuple and args:
            if len(args) == 2 and args[1] is Ellipsis:
                return all(_conforms(v, args[0], depth + 1) for v in value)
            return len(args) == len(value) and all(
                _conforms(v, a, depth + 1) for v, a in zip(value, args, strict=True))
        if origin in (list, set, frozenset) and args:
            return all(_conforms(v, args[0], depth + 1) for v in value)
        if origin is dict and len(args) == 2:
            return all(_conforms(k, args[0], depth + 1) and _conforms(v, args[1], depth + 1)
                       for k, v in value.items())
        return True
    if hint is float:
        return isinstance(value, (int, float, np.floating, np.integer)) and not isinstance(
            value, bool)
    if hint is int:
        return isinstance(value, (int, np.integer)) and not isinstance(value, bool)
    if isinstance(hint, type):
        if typing.get_origin(hint) is None and getattr(hint, "_is_protocol", False):
            return True
        return isinstance(value, hint)
    return True


def check_fields(obj: Any, name: str) -> None:
    """Refuse (StateError) a built dataclass whose field does not fit its annotation.

    Args:
        obj: the dataclass built from the file.
        name: its class's `module.Class`.

    Raises:
        StateError: a field that does not fit its annotation.
    """
    if not dataclasses.is_dataclass(obj) or isinstance(obj, type):
        return
    hints = _hints(type(obj))
    for f in dataclasses.fields(obj):
        hint = hints.get(f.name, Any)
        value = getattr(obj, f.name)
        if not _conforms(value, hint):
            raise StateError(f"{name}.{f.name}: expected {_hint_text(hint)}, "
                             f"found {_found_text(value, hint)}")


def _hint_text(hint: Any) -> str:
    """The annotation as written: `dict[str, float]`, not its bare origin `dict`."""
    if typing.get_origin(hint) is not None:
        return str(hint).replace("typing.", "")
    return getattr(hint, "__name__", None) or str(hint).replace("typing.", "")


def _found_text(value: Any, hint: Any) -> str:
    """The value's type, and for a container of the right type the first item that is wrong.

    So that a dict of wrong items does not read "expected dict[...], found dict" (issue 22).
    """
    found = type(value).__name__
    origin, args = typing.get_origin(hint), typing.get_args(hint)
    if not (isinstance(origin, type) and isinstance(value, origin)):
        return found
    value = cast(Any, value)  # the isinstance above narrowed it to `object`
    if origin is dict and len(args) == 2:
        for k, v in value.items():
            if not (_conforms(k, args[0]) and _conforms(v, args[1])):
                return f"{found} with the item {k!r}: {v!r}"[:120]
    elif origin in (list, tuple, set, frozenset):
        for v in value:
            if not any(_conforms(v, a) for a in args if a is not Ellipsis):
                return f"{found} with the item {v!r}"[:120]
        if origin is tuple and args and args[-1] is not Ellipsis and len(args) != len(value):
            return f"{found} of {len(value)} items"
    return found

