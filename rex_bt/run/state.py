"""Save a halted run to disk and load it again, so `rex run --resume STATE` carries it on.

Design: at a halt the tree has already stopped the running leaf, which left its undone work in
`ctx.interrupted`. Everything else that decides the rest of the run lives in two objects, saved
together (so shared references such as the tally stay shared): the supervisor's `RunContext`
(world model, knowledge and planner state, strategy caches, tally, link counters, the machine's
q and tool, the safety monitor with the fault schedule's fired events, the steps and the events so
far, which are the log) and the ground (`SimulatedSite`: soil arrays, RNG state, clock, gas).
Left out and rebuilt on load: the pinocchio arm (reloaded from the scenario's truck), the tree
(rebuilt by the runner, whose re-entered activity takes its plan from `ctx.interrupted`) and the
event listeners (the resumed run's own).

The file is data, never code: JSON (`"format": "rex-state"`, `"version"`) whose object graph
names only REX's own data classes (`rex_bt.run.state_codec`), checked whole before anything is
built. It is written to a temporary name in the same folder and then `os.replace`d, so a crash never
leaves a half-written state.
"""

from __future__ import annotations

import json
import os
import stat
import tempfile
from pathlib import Path
from typing import Any, BinaryIO

from rex_bt.record.events import EventBus
from rex_bt.run.saved import SavedRun
from rex_bt.run.state_codec import StateError, build_graph, check_graph, encode_graph
from rex_bt.run.state_values import check_saved
from rex_bt.sim.site import SimulatedSite

STATE_FORMAT = "rex-state"
STATE_VERSION = 6  # 2: typed event payloads; 3: a re-sent rest keeps its passes and motions;
# 4: one type per event field; 5: the run's record in rex_bt.record, the ground's own monitoring
# sensors, commands with their trajectories (issue 23); 6: the ground drives free moves too
MAX_STATE_BYTES = 256 * 2**20  # a saved paper run is about 1 MB
# JSON nodes: a saved paper run has 50k-100k, a run paused to the tick limit about 5 M (some 25 a
# tick in its log). Decoded, a node costs 50-200 bytes where the file spends 2 ("0,"), so bytes
# alone let a 241 MB file take 2 GB; the nodes are counted before anything is decoded.
MAX_STATE_NODES = 6_000_000
_READ_CHUNK = 8 * 2**20
_SEPARATORS = (b",", b":", b"[", b"{")  # every JSON node but the first follows one of these
__all__ = ["STATE_FORMAT", "STATE_VERSION", "StateError", "load_state", "save_state"]


def save_state(path: str | Path, saved: SavedRun) -> Path:
    """Write `saved` atomically (temp file + os.replace); listeners and the arm stay out.

    Args:
        path: the state file to write.
        saved: the halted run (its ground must be the simulator).

    Returns:
        The path written.

    Raises:
        StateError: the ground is not the simulator's, or the run is not plain data.
    """
    target = Path(path)
    if not isinstance(saved.ground, SimulatedSite):
        raise StateError(f"{path}: a run on a {type(saved.ground).__name__} cannot be saved "
                         "(only the simulated ground is data)")
    bus, machine = saved.ctx.bus, saved.ctx.machine
    arm = machine.arm
    machine.arm = None  # type: ignore[assignment]
    try:
        doc = {"format": STATE_FORMAT, "version": STATE_VERSION, "strategy": saved.strategy,
               "seed": saved.seed, "ticks": saved.ticks, "world": saved.ctx.scenario.source,
               "run": _encoded(saved, bus)}
        write_document(target, doc)
    finally:
        machine.arm = arm
    return target


def write_document(target: Path, doc: dict[str, Any]) -> None:
    """Write a JSON document atomically (temp file beside it, fsync, `os.replace`).

    Args:
        target: the file to write.
        doc: the JSON-ready document.

    Raises:
        OSError: the file cannot be written (the temporary file is removed, the old one kept).
    """
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", dir=target.parent or Path("."))
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            json.dump(doc, f, separators=(",", ":"), allow_nan=False)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, target)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _encoded(saved: SavedRun, bus: EventBus) -> Any:
    """The run as data, its event bus without the listeners (the resumed run brings its own)."""
    with bus.detached():
        return encode_graph(saved)


def read_document(path: str | Path, fmt: str = STATE_FORMAT, version: int = STATE_VERSION,
                  what: str = "REX state") -> dict[str, Any]:
    """A REX JSON document's header and body, refused unless it has this format and version.

    Args:
        path: the file.
        fmt: its `format` field.
        version: its `version` field.
        what: what the file is called in an error ("REX transcript").

    Returns:
        The parsed document (not yet checked as an object graph).

    Raises:
        StateError: not such a file, too large, or another version.
    """
    try:
        info = os.stat(path)
        if not stat.S_ISREG(info.st_mode):
            raise StateError(f"{path}: expected a regular {what} file, found a "
                             f"{'directory' if stat.S_ISDIR(info.st_mode) else 'special file'}")
        if info.st_size > MAX_STATE_BYTES:
            raise StateError(f"{path}: expected a {what} file of at most "
                             f"{MAX_STATE_BYTES // 2**20} MB, found {info.st_size} bytes")
        with open(path, "rb") as f:
            _check_nodes(f, path, what)
            f.seek(0)
            raw = f.read(MAX_STATE_BYTES + 1)
        doc = json.loads(raw.decode("utf-8"), parse_constant=_no_constant)
    except StateError:
        raise
    except (OSError, UnicodeDecodeError, ValueError, RecursionError) as err:
        reason = str(err).splitlines()[0][:120] if str(err) else type(err).__name__
        raise StateError(f"{path}: not a {what} file (expected JSON with \"format\": "
                         f"\"{fmt}\"): {reason}") from err
    if not isinstance(doc, dict) or doc.get("format") != fmt:
        raise StateError(f"{path}: not a {what} file (expected JSON with \"format\": "
                         f"\"{fmt}\")")
    if doc.get("version") != version:
        raise StateError(f"{path}: {what} version {doc.get('version')!r} is not supported "
                         f"(expected {version})")
    return doc


def _check_nodes(f: BinaryIO, path: str | Path, what: str) -> None:
    """Refuse a file with more than MAX_STATE_NODES JSON nodes, counted as it is read in chunks.

    Each node but the first follows a separator (`,` `:` `[` `{`; base64 has none), so their
    count bounds the nodes from above, in little memory and at memchr speed: 0.2 s for 241 MB.
    """
    nodes = 1
    while chunk := f.read(_READ_CHUNK):
        nodes += sum(chunk.count(sep) for sep in _SEPARATORS)
        if nodes > MAX_STATE_NODES:
            raise StateError(f"{path}: expected a {what} file of at most {MAX_STATE_NODES} "
                             f"JSON nodes, found more")


def _no_constant(name: str) -> float:
    raise ValueError(f"{name} is not JSON")


def load_state(path: str | Path) -> SavedRun:
    """Read a state file (checked whole before anything is built) and reload its arm model.

    Args:
        path: a state file `save_state` wrote.

    Returns:
        The `SavedRun`, its values checked as their loaders check them.

    Raises:
        StateError: not a REX state of this version, or a value no input gives.
    """
    doc = read_document(path)
    body = doc.get("run")
    try:
        check_graph(body)
        if not (isinstance(body, dict) and body.get("$obj") == "rex_bt.run.saved.SavedRun"):
            raise StateError("run: expected a saved run (rex_bt.run.saved.SavedRun)")
        saved = build_graph(body)
    except StateError as err:
        raise StateError(f"{path}: not a valid REX state: {err}") from err
    except RecursionError as err:
        raise StateError(f"{path}: not a valid REX state: nested too deeply") from err
    if saved.version != STATE_VERSION:
        raise StateError(f"{path}: REX state version {saved.version!r} is not supported")
    try:
        check_saved(saved)  # its values, as its world's and rulebook's loaders check them
    except StateError as err:
        raise StateError(f"{path}: not a valid REX state: {err}") from err
    return saved
