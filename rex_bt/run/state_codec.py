"""A saved run as plain JSON data: an object graph of allow-listed REX classes, never code.

Why not pickle: unpickling calls whatever the file names (`__reduce__` -> `os.system`). Here a
file can only name classes from the allow-list in `rex_bt.run.state_classes` (the supervisor's
and the ground's own data classes); an object is built with `cls.__new__` and its attributes
set directly, so no constructor, `__reduce__` or import named by the file ever runs. The whole
document is checked first (`check_graph`: tags, class names, attribute names, array dtypes and
byte counts, references), and only then built (`build_graph`), after which each dataclass's
fields are checked against their annotations (`state_classes.check_fields`).

Nodes: JSON null/bool/int/str stand for themselves; a finite float is a JSON number; everything
else is an object with one tag: `$float` (inf/nan), `$list`, `$tuple`, `$dict` (pairs),
`$set`, `$frozenset`, `$nd` (numpy array: dtype, shape, base64 bytes), `$nps` (numpy scalar),
`$obj` (class, attrs), `$ref` (an earlier node with an `id`, so shared objects stay shared).
"""

from __future__ import annotations

import base64
import binascii
import dataclasses
import math
import re
from typing import Any

import numpy as np

from rex_bt.run.state_attrs import check_attribute_types, check_blackboard, check_names
from rex_bt.run.state_classes import OWN_STATE, StateError, allowed, check_fields, class_name

_DTYPES = frozenset({"|b1", "|i1", "|u1", "<i2", "<u2", "<i4", "<u4", "<i8", "<u8", "<f4", "<f8"})
_ATTR = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
MAX_DEPTH = 200  # deeper than any saved run; a deeper file is refused, not a RecursionError
MAX_ARRAY_BYTES = 512 * 2**20


def _slot_names(cls: type) -> list[str]:
    names: list[str] = []
    for klass in cls.__mro__:
        slots = klass.__dict__.get("__slots__", ())
        for name in (slots,) if isinstance(slots, str) else slots:
            if name not in ("__dict__", "__weakref__") and name not in names:
                names.append(name)
    return names


def _attrs_of(obj: object) -> dict[str, Any]:
    cls = type(obj)
    if class_name(cls) in OWN_STATE:
        state: Any = obj.__getstate__()
        return dict(state)
    attrs = dict(getattr(obj, "__dict__", {}))
    for name in _slot_names(cls):
        if hasattr(obj, name):
            attrs[name] = getattr(obj, name)
    return attrs


# -- encoding ---------------------------------------------------------------------------------
class _Encoder:
    def __init__(self) -> None:
        self.ids: dict[int, int] = {}
        self.keep: list[object] = []  # memoised objects stay alive, so ids are not reused

    def _memo(self, obj: object) -> tuple[int, bool]:
        key = id(obj)
        if key in self.ids:
            return self.ids[key], True
        self.ids[key] = n = len(self.ids)
        self.keep.append(obj)
        return n, False

    def encode(self, obj: object, where: str = "run") -> Any:
        if obj is None or isinstance(obj, (bool, str)):
            return obj
        if isinstance(obj, int) and not isinstance(obj, np.integer):
            return int(obj)
        if isinstance(obj, float) and not isinstance(obj, np.floating):
            return float(obj) if math.isfinite(obj) else {"$float": repr(float(obj))}
        if isinstance(obj, np.generic):
            return {"$nps": obj.dtype.str, "b64": base64.b64encode(obj.tobytes()).decode()}
        if isinstance(obj, tuple):
            return {"$tuple": [self.encode(v, where) for v in obj]}
        if isinstance(obj, frozenset):
            return {"$frozenset": [self.encode(v, where) for v in obj]}
        n, seen = self._memo(obj)
        if seen:
            return {"$ref": n}
        if isinstance(obj, np.ndarray):
            if obj.dtype.str not in _DTYPES:
                raise StateError(f"cannot save {where}: a numpy array of dtype {obj.dtype}")
            data = base64.b64encode(np.ascontiguousarray(obj).tobytes()).decode()
            return {"$nd": obj.dtype.str, "shape": list(obj.shape), "b64": data, "id": n}
        if isinstance(obj, list):
            return {"$list": [self.encode(v, where) for v in obj], "id": n}
        if isinstance(obj, set):
            return {"$set": [self.encode(v, where) for v in obj], "id": n}
        if isinstance(obj, dict):
            return {"$dict": [[self.encode(k, where), self.encode(v, f"{where}[{k!r}]")]
                              for k, v in obj.items()], "id": n}
        name = class_name(type(obj))
        if allowed().get(name) is not type(obj):
            raise StateError(f"cannot save {where}: {name} is not a state-file class")
        attrs = {k: self.encode(v, f"{where}.{k}") for k, v in _attrs_of(obj).items()}
        return {"$obj": name, "id": n, "attrs": attrs}


def encode_graph(obj: object) -> Any:
    """`obj` as JSON-ready data (StateError for anything that is not plain data).

    Args:
        obj: the saved run (or any graph of allowed classes).

    Returns:
        JSON-ready data: objects, shared references and arrays encoded.
    """
    return _Encoder().encode(obj)


# -- checking ---------------------------------------------------------------------------------
_TAGS = {"$float", "$nps", "$tuple", "$frozenset", "$ref", "$nd", "$list", "$set", "$dict",
         "$obj"}


def _fail(where: str, expected: str, found: object) -> StateError:
    text = repr(found)
    return StateError(f"{where}: expected {expected}, found {text[:60]}")


def _array_bytes(node: dict[str, Any], where: str) -> bytes:
    dtype = node.get("$nd", node.get("$nps"))
    if not isinstance(dtype, str) or dtype not in _DTYPES:
        raise _fail(where, f"a numpy dtype among {sorted(_DTYPES)}", dtype)
    if not isinstance(node.get("b64"), str):
        raise _fail(where, "base64 text in 'b64'", node.get("b64"))
    if len(node["b64"]) > MAX_ARRAY_BYTES * 4 // 3 + 4:
        raise _fail(where, f"an array of at most {MAX_ARRAY_BYTES} bytes", "a larger one")
    try:
        raw = base64.b64decode(node["b64"], validate=True)
    except (binascii.Error, ValueError) as err:
        raise _fail(where, "base64 text in 'b64'", str(err)) from err
    size = np.dtype(dtype).itemsize
    if "$nps" in node:
        count = 1
    else:
        shape = node.get("shape")
        if not (isinstance(shape, list) and len(shape) <= 8 and all(
                isinstance(d, int) and not isinstance(d, bool) and d >= 0 for d in shape)):
            raise _fail(where, "a shape of at most 8 non-negative ints", shape)
        count = math.prod(shape)
    if len(raw) != count * size:
        raise _fail(where, f"{count * size} bytes of {dtype}", f"{len(raw)} bytes")
    return raw


class _Checker:
    """Walks the document once: every node well formed, every class allowed, refs backwards."""

    def __init__(self) -> None:
        self.ids: set[int] = set()

    def check(self, node: Any, where: str, depth: int = 0) -> None:
        if depth > MAX_DEPTH:
            raise _fail(where, f"nesting at most {MAX_DEPTH} deep", "deeper")
        if node is None or isinstance(node, (bool, int, str)):
            return
        if isinstance(node, float):
            if not math.isfinite(node):
                raise _fail(where, "a finite number", node)
            return
        if not isinstance(node, dict):
            raise _fail(where, "a tagged object", type(node).__name__)
        tags = [k for k in node if k in _TAGS]
        if len(tags) != 1:
            raise _fail(where, f"exactly one tag of {sorted(_TAGS)}", sorted(node)[:4])
        tag = tags[0]
        if tag == "$ref":
            ref = node["$ref"]
            if not isinstance(ref, int) or isinstance(ref, bool) or ref not in self.ids or len(
                    node) != 1:
                raise _fail(where, "a reference to an earlier node", node["$ref"])
            return
        if tag in ("$nd", "$list", "$set", "$dict", "$obj"):
            n = node.get("id")
            if not isinstance(n, int) or isinstance(n, bool) or n in self.ids:
                raise _fail(where, "a new integer 'id'", n)
            self.ids.add(n)
        if tag == "$float":  # no saved run holds a NaN: one here would slip past every guard
            if node["$float"] not in ("inf", "-inf"):
                raise _fail(where, "a number (inf or -inf)", node["$float"])
        elif tag in ("$nd", "$nps"):
            raw = _array_bytes(node, where)
            dtype = np.dtype(node.get("$nd", node.get("$nps")))
            if dtype.kind == "f" and np.isnan(np.frombuffer(raw, dtype=dtype)).any():
                raise _fail(where, "numbers (no NaN)", "nan")
        elif tag in ("$tuple", "$frozenset", "$list", "$set"):
            items = node[tag]
            if not isinstance(items, list):
                raise _fail(where, "a list of items", type(items).__name__)
            for i, item in enumerate(items):
                self.check(item, f"{where}[{i}]", depth + 1)
        elif tag == "$dict":
            pairs = node["$dict"]
            if not isinstance(pairs, list):
                raise _fail(where, "a list of [key, value] pairs", type(pairs).__name__)
            for i, pair in enumerate(pairs):
                if not (isinstance(pair, list) and len(pair) == 2):
                    raise _fail(f"{where}[{i}]", "a [key, value] pair", pair)
                self.check(pair[0], f"{where}[{i}].key", depth + 1)
                self.check(pair[1], f"{where}[{i}].value", depth + 1)
        else:
            self._check_object(node, where, depth)

    def _check_object(self, node: dict[str, Any], where: str, depth: int) -> None:
        name = node["$obj"]
        cls = allowed().get(name) if isinstance(name, str) else None
        if cls is None:
            raise _fail(where, "a REX state class", name)
        attrs = node.get("attrs")
        if not isinstance(attrs, dict):
            raise _fail(f"{where} ({name})", "an 'attrs' object", type(attrs).__name__)
        for key in attrs:
            if not _ATTR.match(key) or key.startswith("__"):
                raise _fail(f"{where} ({name})", "attribute names", key)
        if dataclasses.is_dataclass(cls):
            missing = [f.name for f in dataclasses.fields(cls) if f.name not in attrs]
            if missing:
                raise _fail(f"{where} ({name})", f"the field {missing[0]!r}", "none")
        check_names(cls, name, attrs, where)  # no attribute that could shadow a method
        for key, value in attrs.items():
            self.check(value, f"{where}.{key}", depth + 1)


def check_graph(node: Any, where: str = "run") -> None:
    """Refuse (StateError) any document that is not a well-formed graph of allowed classes.

    Args:
        node: the decoded JSON document's body.
        where: its path, for the message.
    """
    _Checker().check(node, where)


# -- building ---------------------------------------------------------------------------------
class _Builder:
    def __init__(self) -> None:
        self.memo: dict[int, Any] = {}

    def build(self, node: Any) -> Any:
        if node is None or isinstance(node, (bool, int, float, str)):
            return node
        if "$ref" in node:
            return self.memo[node["$ref"]]
        if "$float" in node:
            return float(node["$float"])
        if "$nps" in node:
            return np.frombuffer(_array_bytes(node, "scalar"), dtype=node["$nps"])[0]
        if "$tuple" in node:
            return tuple(self.build(v) for v in node["$tuple"])
        if "$frozenset" in node:
            return frozenset(self.build(v) for v in node["$frozenset"])
        if "$nd" in node:
            raw = _array_bytes(node, "array")
            arr = np.frombuffer(raw, dtype=node["$nd"]).reshape(node["shape"]).copy()
            self.memo[node["id"]] = arr
            return arr
        return self._build_container(node)

    def _build_container(self, node: dict[str, Any]) -> Any:
        n = node["id"]
        if "$list" in node:
            out: list[Any] = []
            self.memo[n] = out
            out.extend(self.build(v) for v in node["$list"])
            return out
        if "$set" in node:
            items: set[Any] = set()
            self.memo[n] = items
            items.update(self.build(v) for v in node["$set"])
            return items
        if "$dict" in node:
            table: dict[Any, Any] = {}
            self.memo[n] = table
            for key, value in node["$dict"]:
                table[self.build(key)] = self.build(value)
            return table
        cls = allowed()[node["$obj"]]
        obj: Any = object.__new__(cls)  # no __init__: the file's data, set as it was saved
        self.memo[n] = obj
        attrs = {k: self.build(v) for k, v in node["attrs"].items()}
        if "_blackboard" in attrs or "_blackboard_path" in attrs:
            check_blackboard(attrs.get("_blackboard", {}), attrs.get("_blackboard_path", "start"))
        if node["$obj"] in OWN_STATE and hasattr(cls, "__setstate__"):
            obj.__setstate__(attrs)
        else:
            for key, value in attrs.items():
                object.__setattr__(obj, key, value)
        check_fields(obj, node["$obj"])
        check_attribute_types(obj, node["$obj"])
        return obj


def build_graph(node: Any) -> Any:
    """The objects a checked document describes (StateError when a field has the wrong type).

    Args:
        node: a document `check_graph` accepted.

    Returns:
        The objects it describes.

    Raises:
        StateError: a field or attribute of the wrong type.
    """
    try:
        return _Builder().build(node)
    except StateError:
        raise
    except (TypeError, ValueError, KeyError, AttributeError) as err:
        raise StateError(f"the saved run does not fit REX's classes: {err}") from err
