"""The run log: JSON lines, a header, one line per tick of events, a footer with the result.

The writer is a `Listener`. It buffers a tick's events and writes them as one line when the tick
number changes (and on `close`), flushing every line, so a killed process leaves a log that is valid
up to its last complete line. The reader skips (and counts) malformed lines and refuses an unknown
`log_version`.

Line shapes (each a JSON object with a `type`):
  header  format, log_version, version, world, strategy, rulebook, rules, seed, site (or null)
  tick    tick, t_s, events: [{t_s, kind, data}]; `data` is the payload's `to_json()`
          (`rex_bt.record.event_kinds`), read back with the kind's `from_json`
  result  result (`RunResult.as_json()`)
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from types import TracebackType
from typing import IO, Any

from rex_bt.errors import RexError
from rex_bt.record.event_kinds import EventDataError
from rex_bt.record.events import Event
from rex_bt.record.results import RunResult
from rex_bt.version import __version__
from rex_bt.world.input_files import MAX_LOG_BYTES, InputFileError, read_input_bytes

LOG_FORMAT = "rex-log"
LOG_VERSION = 2  # 2: each event field one type (feedback a list; world_model domain; halt arm_q)


class LogError(RexError):
    """A log file cannot be written or is not a REX log."""


def _plain(value: Any) -> Any:
    """JSON-able form of an event payload: tuples to lists, numpy scalars/arrays to Python."""
    if isinstance(value, float):
        # + 0.0: a rounded zero has no sign. -1e-17 (a wrist roll that should be 0) rounds to
        # -0.0 on one CPU's BLAS kernels and 0.0 on another's; the log must not depend on which.
        return round(value, 6) + 0.0 if math.isfinite(value) else None
    if isinstance(value, bool | int | str) or value is None:
        return value
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_plain(v) for v in value]
    if hasattr(value, "tolist"):  # numpy arrays and scalars
        return _plain(value.tolist())
    if hasattr(value, "as_dict"):  # Cuboid and friends
        return _plain(value.as_dict())
    return str(value)


def _dump(doc: dict[str, Any]) -> str:
    return json.dumps(doc, sort_keys=True, separators=(",", ":"), allow_nan=False)


def make_header(world: str, strategy: str, rulebook: str, seed: int, *,
                rules: str | None = None, site: dict[str, float] | None = None) -> dict[str, Any]:
    """Build the first line of a log: what was run, with which package version."""
    return {
        "type": "header", "format": LOG_FORMAT, "log_version": LOG_VERSION, "version": __version__,
        "world": world, "strategy": strategy, "rulebook": rulebook, "rules": rules, "seed": seed,
        "site": site,
    }


def event_data(event: Event) -> Any:
    """An event's `data` as the log writes it (plain JSON values, floats to 6 decimals)."""
    return _plain(event.payload.to_json())


def tick_line(events: list[Event]) -> dict[str, Any]:
    """The log line of one tick's events (all of one tick, in order; at least one)."""
    first = events[0]
    return {
        "type": "tick", "tick": first.tick, "t_s": round(first.t_s, 6),
        "events": [{"t_s": round(e.t_s, 6), "kind": e.kind, "data": event_data(e)}
                   for e in events],
    }


def result_line(result: RunResult) -> dict[str, Any]:
    """The log's footer line: the run's result."""
    return {"type": "result", "result": result.as_json()}


def dump_line(doc: dict[str, Any]) -> str:
    """One log line's JSON text (keys sorted, compact, no NaN), without its newline."""
    return _dump(doc)


class LogWriter:
    """A `Listener` writing the event stream of one run as JSON lines to `path`."""

    def __init__(self, path: str | Path, header: dict[str, Any]) -> None:
        self.path = Path(path)
        try:
            self._file: IO[str] | None = self.path.open("w", encoding="utf-8", buffering=1)
        except OSError as err:
            raise LogError(f"{path}: cannot write the log: {err.strerror}") from err
        self._tick: int | None = None
        self._buffer: list[Event] = []
        self._write(header)

    def _write(self, doc: dict[str, Any]) -> None:
        if self._file is None:
            raise LogError(f"{self.path}: the log is already closed")
        try:
            self._file.write(_dump(doc) + "\n")
            self._file.flush()
        except OSError as err:  # /dev/full, a /proc file, a disk that filled up mid-run
            raise LogError(f"{self.path}: cannot write the log: {err.strerror or err}") from None

    def __call__(self, event: Event) -> None:
        """Take one event; write the previous tick's line when the tick number changes."""
        if self._tick is not None and event.tick != self._tick:
            self.flush()
        self._tick = event.tick
        self._buffer.append(event)

    def flush(self) -> None:
        """Write the buffered tick, if any, as one line."""
        if not self._buffer:
            return
        self._write(tick_line(self._buffer))
        self._buffer = []

    def close(self, result: RunResult | None = None) -> None:
        """Write the last tick and, when the run finished, the result footer; idempotent."""
        if self._file is None:
            return
        self.flush()
        if result is not None:
            self._write(result_line(result))
        self._file.close()
        self._file = None

    def __enter__(self) -> LogWriter:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.close()


@dataclass(frozen=True)
class TickRecord:
    """One tick line of a log."""

    tick: int
    t_s: float
    events: tuple[Event, ...]


@dataclass(frozen=True)
class RunLog:
    """A log as read back: header, ticks, the result footer if the run finished."""

    header: dict[str, Any]
    ticks: tuple[TickRecord, ...]
    result: dict[str, Any] | None  # `RunResult.as_json()`, None if the run did not finish
    truncated: bool  # the last line was incomplete (cut off mid-write) and was dropped
    skipped: int = 0  # malformed lines in between, skipped
    skipped_events: int = 0  # events of an unknown kind or a shape their kind does not have

    @property
    def events(self) -> tuple[Event, ...]:
        """Every event, in order."""
        return tuple(e for t in self.ticks for e in t.events)


def _tick_record(doc: dict[str, Any]) -> tuple[TickRecord, int]:
    """One tick line, and how many of its events did not read as their kind."""
    tick = int(doc["tick"])
    events: list[Event] = []
    bad = 0
    for e in doc["events"]:
        try:
            events.append(Event.of(float(e["t_s"]), tick, str(e["kind"]), e.get("data", {})))
        except (EventDataError, KeyError, TypeError, ValueError, AttributeError, OverflowError):
            bad += 1
    return TickRecord(tick, float(doc["t_s"]), tuple(events)), bad


def _parse_line(line: bytes) -> dict[str, Any] | None:
    """One JSON-object line, or None when it is not one."""
    try:
        doc = json.loads(line)
    except (UnicodeDecodeError, json.JSONDecodeError, RecursionError):
        return None
    return doc if isinstance(doc, dict) else None


def _header(path: str | Path, doc: dict[str, Any] | None) -> dict[str, Any]:
    """Check the first line is a REX header of a version this reader knows."""
    if doc is None or doc.get("type") != "header" or doc.get("format") != LOG_FORMAT:
        raise LogError(f"{path}: not a REX log: expected a header line of format {LOG_FORMAT!r}")
    version = doc.get("log_version")
    if version != LOG_VERSION or isinstance(version, bool):
        older = (" (an older rex's log: its event fields have other types; run again to write "
                 "a new one)" if isinstance(version, int) and 0 < version < LOG_VERSION else "")
        raise LogError((f"{path}:1: log_version: expected {LOG_VERSION} (this reader's), found "
                        f"{version!r}")[:200] + older)
    return doc


def read_log(path: str | Path) -> RunLog:
    """Read a log: its header (checked), then every tick and result line that reads.

    A line that is not JSON, or a tick/result line of the wrong shape, is skipped and counted
    (`skipped`) rather than ending the read; a last line without its newline was cut off
    mid-write (`truncated`). An event that does not read as its kind (`from_json`) is left
    out and counted (`skipped_events`). The file must be a regular file of at most MAX_LOG_BYTES.
    """
    try:
        raw = read_input_bytes(path, "a REX log file", MAX_LOG_BYTES)
    except InputFileError as err:
        raise LogError(f"{path}: cannot read the log: expected {err.what}, found {err.found}"
                       ) from None
    return parse_log(path, raw)


def parse_log(path: str | Path, raw: bytes) -> RunLog:
    """Read a log's text (`read_log`'s rules; `path` only names it in errors)."""
    lines = raw.split(b"\n")
    truncated = lines[-1] != b""  # a last line without its newline was cut off mid-write
    header = _header(path, _parse_line(lines[0]) if len(lines) > 1 else None)
    ticks: list[TickRecord] = []
    result: dict[str, Any] | None = None
    skipped = skipped_events = 0
    for line in lines[1:-1]:
        doc = _parse_line(line)
        try:
            if doc is None:
                raise ValueError("not a JSON object")
            if doc.get("type") == "tick":
                record, bad = _tick_record(doc)
                ticks.append(record)
                skipped_events += bad
            elif doc.get("type") == "result" and isinstance(doc.get("result"), dict):
                result = dict(doc["result"])
            else:
                raise ValueError(f"unknown line type {doc.get('type')!r}")
        except (KeyError, TypeError, ValueError, AttributeError, OverflowError):
            skipped += 1
    return RunLog(header, tuple(ticks), result, truncated, skipped, skipped_events)
