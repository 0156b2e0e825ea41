"""The JSON form of event payloads: the `Payload` base with its checked `to_json`/`from_json`.

A payload's JSON is the `data` of one event in the run log; the field names are the JSON keys.
A field with `metadata=WHEN_SET` is written only when it is set (so a log says `resent: true`
only for a resent command); every other field is always written, `null` included (and reads as
`null` when a hand-written line leaves it out). Reading
(`from_json`) checks every key and value against the annotations and builds the same types
the run published (boxes as `Cuboid`, sequences as tuples), so a log read back feeds the same
listeners as the live run.
"""

from __future__ import annotations

import types
import typing
from collections.abc import Mapping
from dataclasses import dataclass, fields
from typing import Any, ClassVar, Literal, Self

from rex_bt.world.geometry import Cuboid

JSON = Any
_OMIT = "omit_when_none"
WHEN_SET: Mapping[str, bool] = {_OMIT: True}  # field metadata: written only when not None
BOUND_KEYS = ("min_x", "max_x", "min_y", "max_y", "min_z", "max_z")


class EventDataError(ValueError):
    """An event's JSON does not fit its kind (a hand-edited or foreign log line)."""


def box(c: Cuboid) -> Cuboid:
    """`c` as the log holds it (faces rounded to the micrometre, as `Cuboid.as_dict`).

    = `cuboid_of(c.as_dict())` (a number each, so nothing to check), without the mapping:
    every recorded pass makes one.
    """
    lo, hi = c.lo, c.hi
    return Cuboid((round(float(lo[0]), 6), round(float(lo[1]), 6), round(float(lo[2]), 6)),
                  (round(float(hi[0]), 6), round(float(hi[1]), 6), round(float(hi[2]), 6)))


def cuboid_of(bounds: Mapping[str, Any]) -> Cuboid:
    """A Cuboid from a `min_x` ... `max_z` mapping [m]."""
    return Cuboid.from_bounds(*(_number(bounds[k], k) for k in BOUND_KEYS))


def _number(value: Any, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise EventDataError(f"{where}: expected a number, found {value!r}"[:120])
    return value


def encode(value: Any) -> JSON:
    """`value` as JSON data: boxes as `Cuboid.as_dict()`, tuples as lists."""
    if isinstance(value, Cuboid):
        return value.as_dict()
    if isinstance(value, tuple | list):
        return [encode(v) for v in value]
    if isinstance(value, Mapping):
        return {k: encode(v) for k, v in value.items()}
    return value


def _decode(value: Any, hint: Any, where: str) -> Any:
    """`value` read as `hint`; ints stay ints where a float is expected (the bytes round-trip)."""
    origin, args = typing.get_origin(hint), typing.get_args(hint)
    if hint is Any:
        return value
    if origin in (typing.Union, types.UnionType):
        if value is None and type(None) in args:
            return None
        (inner,) = [a for a in args if a is not type(None)]
        return _decode(value, inner, where)
    if origin is Literal:
        if value not in args:
            raise EventDataError(f"{where}: expected one of {args}, found {value!r}"[:120])
        return value
    if hint is Cuboid:
        if not isinstance(value, Mapping):
            raise EventDataError(f"{where}: expected a box, found {value!r}"[:120])
        try:
            return cuboid_of(value)
        except KeyError as err:
            raise EventDataError(f"{where}: a box without {err}") from None
    if origin is tuple:
        if not isinstance(value, list | tuple):
            raise EventDataError(f"{where}: expected a list, found {value!r}"[:120])
        return tuple(_decode(v, args[0], f"{where}[{i}]") for i, v in enumerate(value))
    if origin in (Mapping, dict):
        if not isinstance(value, Mapping):
            raise EventDataError(f"{where}: expected an object, found {value!r}"[:120])
        return {str(k): _decode(v, args[1], f"{where}.{k}") for k, v in value.items()}
    if hint is float:
        return _number(value, where)
    expected = {bool: bool, int: int, str: str}.get(hint)
    if expected is None:
        raise TypeError(f"{where}: no JSON reading for {hint!r}")
    if not isinstance(value, expected) or (expected is int and isinstance(value, bool)):
        raise EventDataError(f"{where}: expected {expected.__name__}, found {value!r}"[:120])
    return value


_HINTS: dict[type, dict[str, Any]] = {}


def _hints(cls: type) -> dict[str, Any]:
    """The resolved annotations of a payload class (resolved once per class)."""
    if cls not in _HINTS:
        _HINTS[cls] = typing.get_type_hints(cls)
    return _HINTS[cls]


@dataclass(frozen=True)
class Payload:
    """What one event says; subclasses name their kind in `KIND`."""

    KIND: ClassVar[str] = ""

    def to_json(self) -> dict[str, JSON]:
        """The event's `data` as the log writes it."""
        out: dict[str, JSON] = {}
        for f in fields(self):
            value = getattr(self, f.name)
            if value is None and f.metadata.get(_OMIT):
                continue
            out[f.name] = encode(value)
        return out

    @classmethod
    def from_json(cls, data: Mapping[str, JSON]) -> Self:
        """Read the event's `data` back (EventDataError when it does not fit this kind)."""
        if not isinstance(data, Mapping):
            raise EventDataError(f"{cls.KIND}: expected an object, found {data!r}"[:120])
        hints = _hints(cls)
        known = {f.name: f for f in fields(cls)}
        extra = sorted(set(data) - set(known))
        if extra:
            raise EventDataError(f"{cls.KIND}: unknown field {extra[0]!r}")
        values: dict[str, Any] = {}
        for name in known:
            if name in data:
                values[name] = _decode(data[name], hints[name], f"{cls.KIND}.{name}")
            elif type(None) in typing.get_args(hints[name]):
                values[name] = None  # a nullable field left out reads as null
            else:
                raise EventDataError(f"{cls.KIND}: missing field {name!r}")
        return cls(**values)
